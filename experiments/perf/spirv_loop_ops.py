#!/usr/bin/env python3
"""Counts, per loop of a compute shader specialized with spirv-opt, its atomics, barriers and
64-bit integer instructions: a static check that a variant's per-fragment loop does no
64-bit arithmetic (issue 9: NVIDIA emulates 64-bit integer products and divisions).

usage: spirv_loop_ops.py SHADER.spv "ID:VALUE ID:VALUE ..."   (spec constant ids and values)
Needs spirv-opt and spirv-dis (SPIRV-Tools) on PATH."""
import re
import subprocess
import sys
import tempfile


def specialized_text(spv, spec):
    with tempfile.TemporaryDirectory() as d:
        steps = [["--set-spec-const-default-value", spec], ["--freeze-spec-const"],
                 ["--fold-spec-const-op-composite", "-O"]]
        src = spv
        for i, args in enumerate(steps):
            out = f"{d}/{i}.spv"
            subprocess.run(["spirv-opt", *args, src, "-o", out], check=True)
            src = out
        return subprocess.run(["spirv-dis", src], check=True, capture_output=True, text=True).stdout


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    lines = specialized_text(sys.argv[1], sys.argv[2]).split("\n")
    labels = {}
    for i, line in enumerate(lines):
        m = re.match(r"\s*(%\w+) = OpLabel", line)
        if m:
            labels[m.group(1)] = i
    op64 = re.compile(r"= Op(\w+) %u?long\b")
    for i, line in enumerate(lines):
        m = re.search(r"OpLoopMerge (%\w+) (%\w+)", line)
        if not m:
            continue
        # A structured loop's blocks lie between its header's label and its merge block.
        start = max(v for v in labels.values() if v <= i)
        body = lines[start:labels[m.group(1)]]
        ops = {}
        for b in body:
            o = op64.search(b)
            if o and o.group(1) != "Phi":
                ops[o.group(1)] = ops.get(o.group(1), 0) + 1
        atomics = sum("OpAtomic" in b for b in body)
        barriers = sum("OpControlBarrier" in b for b in body)
        print(f"loop at SPIR-V line {start}: {atomics} atomics, {barriers} barriers, 64-bit integer ops "
              f"{ops if ops else 'none'}")


if __name__ == "__main__":
    main()
