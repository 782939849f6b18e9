#!/usr/bin/python3
"""Draws D* and F_L* against Y* for several two-disk runs in one figure, in the manner of the
paper's Figures 21 and 22, each panel titled with the run's label and the paper's.

Needs Debian's python3-matplotlib (docs only).
  /usr/bin/python3 bench/plot_points.py OUT.svg RUNDIR:TITLE [RUNDIR:TITLE ...]
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    out, specs = sys.argv[1], sys.argv[2:]
    fig, axes = plt.subplots(2, len(specs), figsize=(3.4 * len(specs), 5.2), squeeze=False)
    for k, spec in enumerate(specs):
        run, _, title = spec.partition(":")
        with open(os.path.join(run, "observables.csv")) as f:
            rows = list(csv.DictReader(f))
        result = json.load(open(os.path.join(run, "result.json")))
        y = [float(r["Y*"]) for r in rows]
        d = [float(r["D*"]) for r in rows]
        fl = [float(r.get("F_L*_leading", 0)) for r in rows]
        label = result.get("pattern")
        regime = result.get("contact_regime")
        re = result.get("re_measured")
        axes[0][k].plot(y, d, "k-", lw=0.9)
        axes[0][k].set_title(f"{title}\nsettler: pattern {label}, {regime}; Re {re:.0f}",
                             fontsize=8)
        axes[1][k].plot(y, fl, "k-", lw=0.7)
        axes[1][k].set_xlabel("Y*")
        for ax in (axes[0][k], axes[1][k]):
            ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("D*")
    axes[1][0].set_ylabel("F_L* (on the leading disk)")
    fig.tight_layout()
    fig.savefig(out)


if __name__ == "__main__":
    main()
