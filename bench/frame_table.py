"""One row per run of bench/fig12-frame.sh, in the lab frame: a boosted run's parameters name
its frame velocity V (cells per step along +y), taken off the bodies' velocity. Re from the
leading disk's mean fall over the second half of the steps; the half ranges of both pitches and
the range of D* over that half; the labels of `settler classify` (RUN.class.json): for a boosted
run the contact regime only, which does not depend on the frame (the pattern reads the fall in
the lattice's frame)."""
import json
import sys

import h5py
import pandas as pd

print("| run | V | Re | theta leading | theta trailing | D* | label |")
print("|---|---|---|---|---|---|---|")
for run in sys.argv[1:]:
    scene = json.load(open(run + "/scene.json"))
    v = scene.get("parameters", {}).get("frame_velocity", 0.0)
    nu, deq = scene["fluid"]["viscosity"], scene["parameters"]["deq"]
    d = pd.read_csv(run + "/observables.csv")
    late = d[d["step"] > d["step"].max() / 2]
    half = lambda col: (late[col].max() - late[col].min()) / 2
    lead = h5py.File(run + "/trajectory.h5", "r")["bodies/leading"]
    step = lead["step"][:]
    m = step > step.max() / 2
    re = -(lead["velocity"][:][m, 1] - v).mean() * deq / nu
    try:
        c = json.load(open(run.rstrip("/") + ".class.json"))
        label = (f"{c.get('pattern')}, {c.get('contact_regime')}" if v == 0 else
                 f"(contact {c.get('contact_regime')})")
    except (OSError, ValueError):
        label = "-"
    print(f"| {run.rstrip('/').split('/')[-1]} | {v:.4f} | {re:.1f} | +-{half('theta_leading'):.0f} | "
          f"+-{half('theta_trailing'):.0f} | {late['D*'].min():.2f}-{late['D*'].max():.2f} | "
          f"{label} |")
