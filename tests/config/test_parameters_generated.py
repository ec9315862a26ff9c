#!/usr/bin/env python3
"""docs/parameters.md and the shipped config files are generated from the parameter declarations:
each must equal fcs_params_doc's output byte for byte.

    test_parameters_generated.py --repo DIR --generator PATH/TO/fcs_params_doc
"""
import argparse
import difflib
import subprocess
import sys
import tempfile
from pathlib import Path


def differs(name, committed, generated, regenerate):
    """Prints the diff of a generated file that differs from its committed copy; True then."""
    if committed == generated:
        return False
    diff = list(difflib.unified_diff(committed.decode(errors="replace").splitlines(True),
                                     generated.decode(errors="replace").splitlines(True),
                                     f"{name} (committed)", "fcs_params_doc"))
    print(f"{name} differs from the output of fcs_params_doc (it is generated: edit a declaration in "
          f"nodes/config/src/params/ or the core's default, not the file). Regenerate it from the repository "
          f"root with\n  {regenerate}\nand commit it. The diff:\n" + "".join(diff[:80]), file=sys.stderr)
    return True


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repo", required=True)
    ap.add_argument("--generator", required=True)
    args = ap.parse_args()
    repo = Path(args.repo)
    bad = 0
    reference = subprocess.run([args.generator], capture_output=True, check=True, timeout=60).stdout
    bad += differs("docs/parameters.md", (repo / "docs/parameters.md").read_bytes(), reference,
                   "build/nodes/config/fcs_params_doc > docs/parameters.md")
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([args.generator, "--config-dir", tmp], check=True, timeout=60)
        written = sorted(p.relative_to(tmp) for p in Path(tmp).rglob("*.yaml"))
        if len(written) < 8:
            print(f"fcs_params_doc --config-dir wrote {len(written)} files, expected the 8 declared ones",
                  file=sys.stderr)
            bad += 1
        for rel in written:
            committed = repo / "config" / rel
            if not committed.exists():
                print(f"config/{rel} is generated but not committed", file=sys.stderr)
                bad += 1
                continue
            bad += differs(f"config/{rel}", committed.read_bytes(), (Path(tmp) / rel).read_bytes(),
                           "build/nodes/config/fcs_params_doc --config-dir config")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
