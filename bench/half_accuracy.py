#!/usr/bin/env python3
"""Tables of bench/half-accuracy.sh's runs: 16-bit storage against float (docs/ACCURACY.md).

  /usr/bin/python3 bench/half_accuracy.py OUT_DIR

Disk: C_D and Re_dc of each precision, and C_D relative to the float run of the same d_eq and
Re. Pair: measured Re, labels and confidence, and against the float run: the largest difference
of each disk's height Y* (in d_eq) over the common steps, and each disk's mean vertical
hydrodynamic force over the second half of the run ("drag"), relative to float's.
"""
import glob
import json
import os
import sys

import h5py
import numpy as np


def disk_table(out):
    path = os.path.join(out, "disk.jsonl")
    if not os.path.exists(path):
        return
    rows = [json.loads(l) for l in open(path) if l.strip()]
    print("\n| d_eq | Re_dc target | precision | Re_dc | C_D | C_D vs float | seconds |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        ref = [x for x in rows if x["deq"] == r["deq"] and x["re_target"] == r["re_target"]
               and x["precision"] == "float"]
        rel = (r["cd"] / ref[0]["cd"] - 1) if ref else float("nan")
        print(f"| {r['deq']:g} | {r['re_target']:g} | {r['precision']} | {r['re']:.2f} | "
              f"{r['cd']:.4f} | {rel:+.2%} | {r['seconds']:.0f} |")


def heights(run):
    f = h5py.File(os.path.join(run, "trajectory.h5"), "r")
    out = {}
    for name in ("leading", "trailing"):
        g = f["bodies"][name]
        out[name] = (np.asarray(g["step"]), np.asarray(g["position"])[:, 1],
                     np.asarray(g["hydro_force"])[:, 1])
    return out


def pair_table(out):
    # pair-deqD-PREC, and pair-deqD-float-seed2: float again with another seed of the release
    # perturbation, the spread that chaos alone gives (the yardstick for half's differences).
    runs = sorted(glob.glob(os.path.join(out, "pair-deq*-*/result.json")))
    if not runs:
        return
    print("\n| d_eq | precision | Re | pattern | contacts | confidence | steps | ended by | "
          "max dY* leading / trailing | drag vs float, leading / trailing | seconds |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for path in runs:
        run = os.path.dirname(path)
        r = json.load(open(path))
        deq = r["parameters"]["deq"]
        prec = os.path.basename(run).split("-", 2)[2]
        base = os.path.join(out, f"pair-deq{int(deq) if deq == int(deq) else deq}-float")
        dy = drag = "-"
        if os.path.exists(os.path.join(base, "trajectory.h5")) and not run.endswith("-float"):
            a, b = heights(base), heights(run)
            dys, drags = [], []
            for name in ("leading", "trailing"):
                sa, ya, fa = a[name]
                sb, yb, fb = b[name]
                n = min(len(sa), len(sb))
                dys.append(np.max(np.abs(ya[:n] - yb[:n])) / deq)
                h = n // 2
                drags.append(np.mean(fb[h:n]) / np.mean(fa[h:n]) - 1)
            dy = f"{dys[0]:.3f} / {dys[1]:.3f}"
            drag = f"{drags[0]:+.2%} / {drags[1]:+.2%}"
        conf = r.get("classification", {}).get("confidence", {})
        conf = f"{min(conf.values()):.2f}" if conf else "-"
        ended = r.get("until_settled", {}).get("ended_by", "-")
        print(f"| {deq:g} | {prec} | {r['re_measured']:.1f} | {r['pattern']} | "
              f"{r['contact_regime']} | {conf} | {r['steps']} | {ended} | {dy} | {drag} | "
              f"{r['seconds']:.0f} |")


def main():
    out = sys.argv[1]
    verify = os.path.join(out, "verify-half.md")
    if os.path.exists(verify):
        print(open(verify).read())
    disk_table(out)
    pair_table(out)


if __name__ == "__main__":
    main()
