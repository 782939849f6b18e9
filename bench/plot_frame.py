"""The Fig 12 pair's pitch and gap against time for runs of bench/fig12-frame.sh (issue 35): one
column per run, theta of both disks above, D* below. Time is in units of d_eq / u_ref (about a
d_eq of fall), since a boosted run's fall in the lattice is not the lab's.
    /usr/bin/python3 bench/plot_frame.py OUT.png LABEL=RUN_DIR ..."""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pandas as pd

out, runs = sys.argv[1], [a.split("=", 1) for a in sys.argv[2:]]
fig, axes = plt.subplots(2, len(runs), figsize=(4.2 * len(runs), 5.2), sharex=True,
                         sharey="row", squeeze=False)
for k, (label, run) in enumerate(runs):
    p = json.load(open(run + "/scene.json"))["parameters"]
    d = pd.read_csv(run + "/observables.csv")
    t = d["step"] * p["u_ref"] / p["deq"]
    top, bottom = axes[0][k], axes[1][k]
    top.plot(t, d["theta_trailing"], lw=0.8, label="trailing")
    top.plot(t, d["theta_leading"], lw=0.8, label="leading")
    top.set_title(label, fontsize=10)
    bottom.plot(t, d["D*"], lw=0.8, color="k")
    bottom.set_xlabel("t u_ref / d_eq")
    top.grid(alpha=0.3)
    bottom.grid(alpha=0.3)
axes[0][0].set_ylabel("theta (deg)")
axes[1][0].set_ylabel("D* (centre distance / d_eq)")
axes[0][0].legend(fontsize=8)
fig.tight_layout()
fig.savefig(out, dpi=90)
