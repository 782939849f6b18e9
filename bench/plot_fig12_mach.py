"""The Fig 12 pair's pitch and gap against the fall for runs at several u_ref (issue 35,
bench/fig12-mach.sh): one column per run, theta of both disks above, D* below.
    /usr/bin/python3 bench/plot_fig12_mach.py OUT.png LABEL=RUN_DIR ..."""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pandas as pd

out, runs = sys.argv[1], [a.split("=", 1) for a in sys.argv[2:]]
fig, axes = plt.subplots(2, len(runs), figsize=(4.2 * len(runs), 5.2), sharex=True,
                         sharey="row", squeeze=False)
for k, (label, run) in enumerate(runs):
    d = pd.read_csv(run + "/observables.csv")
    top, bottom = axes[0][k], axes[1][k]
    top.plot(d["Y*"], d["theta_trailing"], lw=0.8, label="trailing")
    top.plot(d["Y*"], d["theta_leading"], lw=0.8, label="leading")
    top.set_title(label, fontsize=10)
    bottom.plot(d["Y*"], d["D*"], lw=0.8, color="k")
    bottom.set_xlabel("Y* (fall in d_eq)")
    top.grid(alpha=0.3)
    bottom.grid(alpha=0.3)
axes[0][0].set_ylabel("theta (deg)")
axes[1][0].set_ylabel("D* (centre distance / d_eq)")
axes[0][0].legend(fontsize=8)
fig.tight_layout()
fig.savefig(out, dpi=90)
