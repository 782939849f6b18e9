#!/usr/bin/env python3
"""Report of bench/dispatch-vs-native.sh: per figure, the medians of each build and the median of
the per-round ratios (dispatched / native speed; the two binaries ran one after the other in each
round, so a round's ratio is free of the machine's drift between rounds).
  python3 bench/dispatch_vs_native.py RUNS.jsonl OUT.json"""
import json
import statistics
import sys


def main(runs_path, out_path):
    runs = [json.loads(line) for line in open(runs_path) if line.strip()]
    rows = {}
    for r in runs:
        if r["bench"] == "lattice":
            key = ("lattice", r["size"], r["precision"])
            value = {"sweep": r["mlups"]["sweep"], "step": r["mlups"]["step"]}
        else:
            key = ("coupled", 8, r["precision"])
            value = {"fluid_step_ms": r["fluid_step_ms"], "coupled_step_ms": r["coupled_step_ms"]}
        slot = rows.setdefault(key, {}).setdefault(r["build"], {"target": r["simd"]["target"]})
        for k, v in value.items():
            slot.setdefault(k, {})[r["round"]] = v
    table = []
    print(f"{'bench':<8} {'size':>5} {'precision':<9} {'figure':<16} {'dispatched':>11} "
          f"{'native':>9} {'ratio':>7} {'rounds':>6}  targets")
    for key in sorted(rows):
        builds = rows[key]
        if "dispatched" not in builds or "native" not in builds:
            continue
        for figure in [k for k in builds["dispatched"] if k != "target"]:
            d, n = builds["dispatched"][figure], builds["native"][figure]
            paired = sorted(set(d) & set(n))
            # Speed ratio: higher is better for MLUPS, lower for milliseconds.
            ratios = [d[k] / n[k] if "ms" not in figure else n[k] / d[k] for k in paired]
            entry = {"bench": key[0], "size": key[1], "precision": key[2], "figure": figure,
                     "dispatched": statistics.median(d.values()),
                     "native": statistics.median(n.values()),
                     "speed_ratio": statistics.median(ratios), "ratios": ratios,
                     "rounds": len(paired), "dispatched_target": builds["dispatched"]["target"],
                     "native_target": builds["native"]["target"]}
            table.append(entry)
            print(f"{key[0]:<8} {key[1]:>5} {key[2]:<9} {figure:<16} {entry['dispatched']:>11.2f} "
                  f"{entry['native']:>9.2f} {entry['speed_ratio']:>7.3f} {len(paired):>6}  "
                  f"{entry['dispatched_target']} / {entry['native_target']}")
    json.dump(table, open(out_path, "w"), indent=1)
    print("values: medians; ratio: median over the rounds of dispatched / native speed "
          "(for ms: native / dispatched)")


if __name__ == "__main__":
    main(*sys.argv[1:3])
