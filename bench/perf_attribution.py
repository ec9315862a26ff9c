#!/usr/bin/env python3
"""Where a node's CPU goes, from a `perf record --call-graph dwarf` file (bench/ab_nodes.py --perf):
for each sample, the kernel entry it is under (a syscall, an interrupt, or user code) and the
nearest fcs, Fast DDS or Eigen frame on its stack, so that kernel time (on this PVM guest all of
it shows up as pvm_irq_enable) is charged to the library call that entered the kernel.

    python3 bench/perf_attribution.py FILE.data [TOP]
"""
import collections
import re
import subprocess
import sys

data = sys.argv[1]
top = int(sys.argv[2]) if len(sys.argv) > 2 else 25
out = subprocess.run(["perf", "script", "-i", data, "-F", "tid,ip,sym", "--no-inline"], capture_output=True, text=True).stdout
samples = out.split("\n\n")
by_entry, by_owner, by_tid = collections.Counter(), collections.Counter(), collections.Counter()
n = 0
def short(sym):
    sym = re.sub(r"\(.*", "", sym)
    sym = re.sub(r"<[^<>]*>", "", sym); sym = re.sub(r"<[^<>]*>", "", sym)
    return sym.replace("eprosima::fastrtps::rtps::", "rtps::").replace("eprosima::fastdds::dds::", "dds::").replace("eprosima::fastdds::rtps::", "rtps::")
for s in samples:
    lines = [l.strip() for l in s.strip().splitlines() if l.strip()]
    if not lines: continue
    head = lines[0].split()
    tid = head[0]
    frames = []
    for l in lines[1:]:
        parts = l.split(None, 1)
        frames.append(parts[1] if len(parts) > 1 else "?")
    if not frames: continue
    n += 1
    entry = next((f for f in frames if f.startswith("__x64_sys_") or f.startswith("asm_") or f in ("ret_from_fork",)), None)
    kernel = entry is not None or frames[0] in ("pvm_irq_enable",)
    if entry is None: entry = "(user)" if not kernel else "(kernel, other)"
    owner = next((short(f) for f in frames if ("eprosima" in f or "fcs::" in f or "Eigen" in f) and "std::" not in f[:5]), "(none)")
    by_entry[entry] += 1; by_owner[owner] += 1; by_tid[tid] += 1
print(f"{n} samples")
print("-- kernel entry (syscall) or user:")
for k, v in by_entry.most_common(12): print(f"  {100*v/n:5.1f}%  {k}")
print("-- nearest fcs / Fast DDS / Eigen frame (self + kernel below it):")
for k, v in by_owner.most_common(top): print(f"  {100*v/n:5.1f}%  {k[:150]}")
print("-- threads:")
for k, v in by_tid.most_common(8): print(f"  {100*v/n:5.1f}%  tid {k}")
