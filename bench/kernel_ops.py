#!/usr/bin/env python3
"""Vector instructions per vector of cells in the compiled sweep (issue 16): the operation count
behind the compute limit, counted from the object file, not assumed.

  /usr/bin/python3 bench/kernel_ops.py [build/engine/CMakeFiles/settler_engine.dir/lattice/stream_collide.cpp.o]

For each storage type, the AVX3 target's MRT sweep without forcing (both parities): the
instructions of its OpenMP body that touch a vector register (zmm/ymm/xmm) and, of those,
the loads/stores and conversions. The body holds one iteration of the x loop (one vector of 16
cells in float arithmetic, 8 in double) plus a few set-up instructions, so the count is per
vector of cells to within those, and the second store sequence of a row's edge vectors (masked
stores, since issue 16's walls inside the sweep): ~90 instructions above the loop's own count.
"""
import re
import subprocess
import sys

obj = sys.argv[1] if len(sys.argv) > 1 else \
    "build/engine/CMakeFiles/settler_engine.dir/lattice/stream_collide.cpp.o"
dump = subprocess.run(["objdump", "-d", "-C", "--no-show-raw-insn", obj], capture_output=True,
                      text=True, check=True).stdout

functions = {}
name = None
for line in dump.splitlines():
    m = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
    if m:
        name = m.group(1)
        functions[name] = []
    elif name and "\t" in line:
        functions[name].append(line.split("\t", 1)[1].strip())

storage = {"float": "float,", "double": "double,",
           "FP16S": "settler::lattice::Half<(settler::lattice::HalfFormat)0>,"}
print("| storage | parity | vector instructions | with a memory operand | conversions | "
      "cells per vector |")
print("|---|---|---|---|---|---|")
for label, key in storage.items():
    for odd in ("false", "true"):
        pattern = (f"N_AVX3::(anonymous namespace)::sweep<{key} {odd}, "
                   "(settler::lattice::CollisionKind)2, (settler::lattice::ForceMode)0")
        body = [ins for n, ins in functions.items() if n.startswith("void settler::lattice::" +
                                                                   pattern) and "omp_fn" in n]
        if not body:
            print(f"| {label} | {'odd' if odd == 'true' else 'even'} | not found | | | |")
            continue
        ins = body[0]
        vec = [i for i in ins if re.search(r"%[xyz]mm", i)]
        mem = [i for i in vec if "(" in i]
        conv = [i for i in vec if re.match(r"vcvt|vpmovzx|vpmovus|vpmovdw|vpackus", i)]
        lanes = 8 if label == "double" else 16
        print(f"| {label} | {'odd' if odd == 'true' else 'even'} | {len(vec)} | {len(mem)} | "
              f"{len(conv)} | {lanes} |")
