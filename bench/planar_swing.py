"""One row per run of bench/fig12-planar.sh: measured Re, the half ranges of both disks' pitch
and the range of D* over the second half of the fall, the largest |phi|, and the labels
(RUN.class.json beside the run directory)."""
import json
import sys

import numpy as np
import pandas as pd

print("| run | Re | theta leading | theta trailing | D* | max phi (deg) | label |")
print("|---|---|---|---|---|---|---|")
for run in sys.argv[1:]:
    d = pd.read_csv(run + "/observables.csv")
    late = d[d["Y*"] > d["Y*"].max() / 2]
    res = json.load(open(run + "/result.json"))
    try:
        c = json.load(open(run + ".class.json"))
    except (OSError, ValueError):
        c = {}
    half = lambda col: (late[col].max() - late[col].min()) / 2
    phi = max(np.abs(d["phi_leading"]).max(), np.abs(d["phi_trailing"]).max())
    status = res.get("status", "")
    print(f"| {run.rstrip('/').split('/')[-1]} | {res.get('re_measured') or 0:.1f} | "
          f"+-{half('theta_leading'):.0f} | +-{half('theta_trailing'):.0f} | "
          f"{late['D*'].min():.2f}-{late['D*'].max():.2f} | {phi:.1e} | "
          f"{c.get('pattern')}, {c.get('contact_regime')}"
          f"{'' if status in ('', 'done', 'finished') else ' (' + status + ')'} |")
