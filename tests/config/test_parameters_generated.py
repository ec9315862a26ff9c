#!/usr/bin/env python3
"""docs/parameters.md is generated: it must equal the output of fcs_params_doc byte for byte.

    test_parameters_generated.py --repo DIR --generator PATH/TO/fcs_params_doc
"""
import argparse
import difflib
import subprocess
import sys
from pathlib import Path

REGENERATE = "build/nodes/config/fcs_params_doc > docs/parameters.md"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repo", required=True)
    ap.add_argument("--generator", required=True)
    args = ap.parse_args()
    generated = subprocess.run([args.generator], capture_output=True, check=True, timeout=60).stdout
    committed = (Path(args.repo) / "docs/parameters.md").read_bytes()
    if committed == generated:
        return 0
    diff = list(difflib.unified_diff(committed.decode(errors="replace").splitlines(True),
                                     generated.decode(errors="replace").splitlines(True),
                                     "docs/parameters.md (committed)", "fcs_params_doc"))
    print("docs/parameters.md differs from the output of fcs_params_doc (it is generated: edit a declaration in "
          f"nodes/config/src/params/, not the file). Regenerate it from the repository root with\n  {REGENERATE}\n"
          "and commit it. The diff:\n" + "".join(diff[:80]), file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
