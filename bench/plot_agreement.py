#!/usr/bin/python3
"""Draws settler's labels against the paper's diagram (issue 17): one row per Table 1 I*, Re on
a log axis, the pattern on the left and the contact regime on the right. The paper's statements
are the background: a region it gives in words is a band, a stated point a dashed line, each
with its allowed set. Every finished job that `settler diagram --compare paper` matched to an
entry is a marker at its measured Re and at the height of its d_eq: filled green where its
label agrees with that entry, filled red where it differs, hollow where its confidence is low;
a square for a point the paper states (its own or an experiment's), a circle for a region (a
job inside both is drawn for each). A job that ended without a result (diverged, failed) is a
grey cross at its target Re, not its measured one.

Needs Debian's python3-matplotlib (docs only).
  build/cli/settler diagram --compare paper --results docs/results/ --json > /tmp/compare.json
  /usr/bin/python3 bench/plot_agreement.py /tmp/compare.json docs/figures/paper_agreement.svg
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ASPECT = {0.00597: "AR 0.1", 0.0286: "AR 0.4", 0.0688: "AR 0.7", 0.137: "AR 1"}
DEQS = [6, 8, 12, 16, 24]


def label_text(values):
    return "{" + ", ".join(str(v) for v in values) + "}"


def draw_entry(ax, entry, which, band):
    allowed = entry["patterns" if which == "pattern" else "contact_regimes"]
    if not allowed:
        return False
    text = label_text(allowed)
    if entry["kind"] == "range":
        # Overlapping regions darken each other; their sets are stacked from the top.
        ax.axvspan(entry["re_from"], entry["re_to"], color="0.75", alpha=0.3, lw=0, zorder=0)
        top = ax.get_ylim()[1]
        ax.text((entry["re_from"] * entry["re_to"]) ** 0.5, top - 0.5 - 2.3 * band, text,
                ha="center", va="top", fontsize=6.5, color="0.3")
    else:
        ax.axvline(entry["re"], color="0.45", ls="--", lw=0.8, zorder=1)
        ax.text(entry["re"], 4.2, text, ha="center", va="bottom", fontsize=6.5, color="0.2",
                rotation=90)
    return True


def draw_matches(ax, entry, which, low):
    agrees_key = "pattern_agrees" if which == "pattern" else "contact_agrees"
    conf_key = "pattern_confidence" if which == "pattern" else "contact_confidence"
    shift = -0.6 if entry["kind"] == "point" else 0.6
    for m in entry["matches"]:
        ok = m[agrees_key]
        if ok is None or m["deq"] == "unknown":
            continue
        colour = "tab:green" if ok else "tab:red"
        hollow = m[conf_key] < low
        ax.plot(m["re_measured"], float(m["deq"]) + shift,
                marker="s" if entry["kind"] == "point" else "o", ms=6.5, ls="none",
                mec=colour, mfc="white" if hollow else colour, mew=1.4, zorder=3)
        value = m["pattern"] if which == "pattern" else m["contact_regime"]
        ax.annotate(str(value)[:4], (m["re_measured"], float(m["deq"]) + shift),
                    textcoords="offset points", xytext=(5, -2), fontsize=5.5, zorder=4)
    for u in entry.get("not_finished", []):
        if u["deq"] == "unknown":
            continue  # no resolution to place it at
        ax.plot(u["re_target"], float(u["deq"]), marker="x", ms=6, color="0.5", ls="none",
                zorder=2)


def main():
    comparison = json.load(open(sys.argv[1]))
    out = sys.argv[2]
    low = comparison["matching"]["low_confidence"]
    istars = sorted(ASPECT)
    deqs = [float(m["deq"]) for e in comparison["entries"] for m in e["matches"]
            if m["deq"] != "unknown"]
    top = max([24.0] + deqs) + 3
    fig, axes = plt.subplots(len(istars), 2, figsize=(9.5, 2.1 * len(istars)), sharex=True,
                             squeeze=False)
    for row, istar in enumerate(istars):
        entries = [e for e in comparison["entries"] if abs(e["istar"] / istar - 1) < 0.01]
        for col, which in enumerate(("pattern", "contact")):
            ax = axes[row][col]
            ax.set_xscale("log")
            ax.set_xlim(8, 1300)
            ax.set_ylim(3, top)
            band = 0
            for e in entries:
                if draw_entry(ax, e, which, band):
                    draw_matches(ax, e, which, low)
                    band += e["kind"] == "range"
            ax.set_yticks([d for d in DEQS if d < top] + [d for d in deqs if d > DEQS[-1]])
            ax.set_ylabel(f"I* {istar:g} ({ASPECT[istar]})\nd_eq", fontsize=8)
            ax.tick_params(labelsize=7)
            if row == 0:
                ax.set_title("falling pattern" if which == "pattern" else "contact regime",
                             fontsize=9)
            if row == len(istars) - 1:
                ax.set_xlabel("Re (eq 5.2, measured)", fontsize=8)
    totals = comparison["totals"]
    fig.suptitle(
        "settler against the paper: patterns {} of {} agree, contact regimes {} of {}\n"
        "green agrees, red differs, hollow: low confidence; square: a stated point, circle: a "
        "region; x: diverged or failed, at its target Re".format(totals["patterns"]["agree"], totals["patterns"]["compared"],
                                     totals["contact_regimes"]["agree"],
                                     totals["contact_regimes"]["compared"]),
        fontsize=7.5)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(out)


if __name__ == "__main__":
    main()
