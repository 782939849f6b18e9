#!/usr/bin/env python3
"""Markdown tables from bench/near-contact.sh's JSON lines (docs/CONTACTS.md).

For each geometry, one row per gap (in radii) and one column per radius and speed: the total
force (lattice, box factor divided out, + the model at the hand-off) over Brenner's exact value;
then the same with the paper's threshold, and the lattice alone.
    python3 bench/near_contact_table.py near-contact.jsonl [HANDOFF]
"""
import json
import sys


def main():
    runs = [json.loads(line) for line in open(sys.argv[1]) if line.strip()]
    handoff = sys.argv[2] if len(sys.argv) > 2 else "0.5"
    for case in ("sphere-wall", "sphere-pair"):
        mine = [r for r in runs if r["case"] == case]
        if not mine:
            continue
        mine.sort(key=lambda r: (r["size"], r["speed"]))
        tau = mine[0]["tau"]
        cols = [f"a {r['size']:g}, Re {r['reynolds']:.2g}" for r in mine]
        for title, pick in ((f"total, hand-off {handoff} cells", lambda row: row["total"][handoff]),
                            ("total, the paper's threshold", lambda row: row["total"]["paper"]),
                            ("lattice alone", lambda row: row["resolved"])):
            print(f"\n{case}, tau {tau:g}: {title} / exact\n")
            print("| gap / a | " + " | ".join(cols) + " |")
            print("|---|" + "---|" * len(cols))
            for i, row in enumerate(mine[0]["by_radius"]):
                cells = [f"{pick(r['by_radius'][i]):.3f}" for r in mine]
                print(f"| {row['gap_radii']:g} | " + " | ".join(cells) + " |")
            worst = max(abs(pick(row) - 1) for r in mine for row in r["by_radius"]
                        if row["gap_radii"] >= 0.05)
            print(f"\nlargest |ratio - 1| from 0.05 to 1 radius: {worst:.3f}")
        print("\nbox factors: " + ", ".join(f"{c}: {r['box_factor']:.3f}" for c, r in zip(cols, mine)))


if __name__ == "__main__":
    main()
