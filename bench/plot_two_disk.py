#!/usr/bin/python3
"""Plots a two-disk run's section 5 observables from DIR/observables.csv against Y* (the fall of
the leading disk), in the layout of the paper's Figure 12: (a) Z*, (b) pitch theta, (c) yaw phi,
(d) F_H* and F_L*; and a second figure of D* and F_L* (Figures 21-22).

Needs Debian's python3-matplotlib (docs only).
  /usr/bin/python3 bench/plot_two_disk.py RUNDIR OUT.svg [--pair OUT2.svg] [--title T]
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(run):
    with open(os.path.join(run, "observables.csv")) as f:
        rows = list(csv.DictReader(f))
    cols = {k: [float(r[k]) for r in rows] for k in rows[0]}
    names = [k[len("Z*_"):] for k in cols if k.startswith("Z*_")]
    return cols, names


def main():
    args = sys.argv[1:]
    run, out = args[0], args[1]
    pair = args[args.index("--pair") + 1] if "--pair" in args else None
    title = args[args.index("--title") + 1] if "--title" in args else os.path.basename(run)
    cols, names = load(run)
    result = json.load(open(os.path.join(run, "result.json")))
    y = cols["Y*"]
    style = {"trailing": ("tab:red", "trailing (1)"), "leading": ("tab:blue", "leading (2)")}
    fig, axes = plt.subplots(4, 1, figsize=(7, 9), sharex=True)
    for n in names:
        c, label = style.get(n, (None, n))
        axes[0].plot(y, cols["Z*_" + n], color=c, label=label)
        axes[1].plot(y, cols["theta_" + n], color=c, label=label)
        axes[2].plot(y, cols["phi_" + n], color=c, label=label)
        if "F_H*_" + n in cols:
            axes[3].plot(y, cols["F_H*_" + n], color=c, label="F_H* " + label)
    if "F_L*_leading" in cols:
        axes[3].plot(y, cols["F_L*_leading"], color="k", lw=0.8, label="F_L* (on leading)")
    for ax, lab in zip(axes, ["Z*", "theta (deg)", "phi (deg)", "F_H*, F_L*"]):
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[3].legend(fontsize=8)
    axes[3].set_xlabel("Y* (fall of the leading disk / d_eq)")
    re = result.get("re_measured")
    fig.suptitle(f"{title}\nmeasured Re = {re:.0f}" if re else title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out)
    if pair and "D*" in cols:
        fig, axes = plt.subplots(2, 1, figsize=(7, 4.5), sharex=True)
        axes[0].plot(y, cols["D*"], "k-")
        axes[0].set_ylabel("D*")
        axes[1].plot(y, cols.get("F_L*_leading", [0] * len(y)), "k-", lw=0.8)
        axes[1].set_ylabel("F_L* (leading)")
        axes[1].set_xlabel("Y*")
        for ax in axes:
            ax.grid(alpha=0.3)
        fig.suptitle(title, fontsize=10)
        fig.tight_layout()
        fig.savefig(pair)


if __name__ == "__main__":
    main()
