"""The Fig 12 pair's pitch and gap against the fall for runs at several u_ref (issue 35,
bench/fig12-mach.sh): one column per run, theta of both disks above, D* below. With --time the
x axis is time in units of d_eq / u_ref (about a d_eq of fall), for runs of bench/fig12-frame.sh:
a boosted run's fall in the lattice is not the lab's.
    /usr/bin/python3 bench/plot_fig12_mach.py [--time] OUT.png LABEL=RUN_DIR ..."""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pandas as pd

args = sys.argv[1:]
by_time = bool(args) and args[0] == "--time"
if by_time:
    args = args[1:]
out, runs = args[0], [a.split("=", 1) for a in args[1:]]
fig, axes = plt.subplots(2, len(runs), figsize=(4.2 * len(runs), 5.2), sharex=True,
                         sharey="row", squeeze=False)
for k, (label, run) in enumerate(runs):
    d = pd.read_csv(run + "/observables.csv")
    if by_time:
        p = json.load(open(run + "/scene.json"))["parameters"]
        x, xlabel = d["step"] * p["u_ref"] / p["deq"], "t u_ref / d_eq"
    else:
        x, xlabel = d["Y*"], "Y* (fall in d_eq)"
    top, bottom = axes[0][k], axes[1][k]
    top.plot(x, d["theta_trailing"], lw=0.8, label="trailing")
    top.plot(x, d["theta_leading"], lw=0.8, label="leading")
    top.set_title(label, fontsize=10)
    bottom.plot(x, d["D*"], lw=0.8, color="k")
    bottom.set_xlabel(xlabel)
    top.grid(alpha=0.3)
    bottom.grid(alpha=0.3)
axes[0][0].set_ylabel("theta (deg)")
axes[1][0].set_ylabel("D* (centre distance / d_eq)")
axes[0][0].legend(fontsize=8)
fig.tight_layout()
fig.savefig(out, dpi=90)
