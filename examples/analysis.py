#!/usr/bin/python3
"""Results in a notebook's language: a campaign's export with pandas, one job's trajectory.h5 with
h5py, and the paper's Figure 12 redrawn with matplotlib (issue 19).

  /usr/bin/python3 examples/analysis.py EXPORT.csv RUN_DIR OUT_PREFIX

EXPORT.csv: `settler export --state DIR --format csv` (or docs/results/*.csv). RUN_DIR: a two-disk
run (`settler run`, or a job directory under the state). Writes OUT_PREFIX-diagram.png (the
campaign's points on the (I*, Re) plane by pattern) and OUT_PREFIX-figure12.png (Z*, theta, phi,
F_H* and F_L* against Y*, computed here from the raw trajectory), and checks the quantities it
computed against the run's own observables.csv. Debian: python3-pandas, python3-h5py,
python3-matplotlib.
"""
import json
import sys
from pathlib import Path

import h5py
import matplotlib
import numpy as np
import pandas as pd

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def quat_axis(q):
    """The disk's symmetry axis (body z) in the world frame from orientations (n x 4: w x y z)."""
    w, x, y, z = q.T
    return np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], axis=1)


def angles(axis):
    """Pitch theta and yaw phi in degrees (paper section 5), the axis turned to point up."""
    a = axis / np.linalg.norm(axis, axis=1, keepdims=True)
    flip = (a[:, 1] < 0) | ((a[:, 1] == 0) & (a[:, 2] < 0))
    a[flip] *= -1
    return (np.degrees(np.arctan2(a[:, 2], a[:, 1])),
            np.degrees(np.arctan2(a[:, 0], np.hypot(a[:, 1], a[:, 2]))))


def trajectory_frame(run):
    """Section 5's observables of a two-disk run, from trajectory.h5 and scene.json."""
    scene = json.loads((run / "scene.json").read_text())
    deq = scene["parameters"]["deq"]
    body = scene["bodies"][0]
    d, length = body["shape"]["diameter"], body["shape"]["length"]
    weight = (body["density"] - 1.0) * np.linalg.norm(scene["gravity"]) * np.pi * d * d / 4 * length
    with h5py.File(run / "trajectory.h5", "r") as f:
        names = list(f["bodies"])
        raw = {n: {k: f[f"bodies/{n}/{k}"][()] for k in f[f"bodies/{n}"]} for n in names}
    half = len(raw[names[0]]["step"]) // 2
    leading = max(names, key=lambda n: -raw[n]["position"][half:, 1].mean())
    frame = pd.DataFrame({"step": raw[leading]["step"]})
    frame["Y*"] = (raw[leading]["position"][0, 1] - raw[leading]["position"][:, 1]) / deq
    for n in names:
        other = names[1 - names.index(n)]
        p = raw[n]["position"]
        frame[f"Z*_{n}"] = (p[:, 2] - p[0, 2]) / deq
        frame[f"theta_{n}"], frame[f"phi_{n}"] = angles(quat_axis(raw[n]["orientation"]))
        line = p - raw[other]["position"]
        line /= np.linalg.norm(line, axis=1, keepdims=True)
        frame[f"F_H*_{n}"] = (raw[n]["hydro_force"] * line).sum(axis=1) / weight
        contact = raw[n]["lubrication_force"] + raw[n]["contact_force"]
        frame[f"F_L*_{n}"] = (contact * line).sum(axis=1) / weight
    return frame, names, scene


def check_against_run(frame, run):
    """The same quantities as the engine wrote them (observables.csv): they must agree."""
    own = pd.read_csv(run / "observables.csv")
    for column in [c for c in frame.columns if c in own.columns and c != "step"]:
        worst = float(np.max(np.abs(frame[column].to_numpy() - own[column].to_numpy())))
        scale = max(1.0, float(np.max(np.abs(own[column]))))
        if worst > 2e-5 * scale:  # the csv holds 6-7 significant digits
            sys.exit(f"{column}: {worst:.3g} from the run's observables.csv")
    return len(own)


def diagram(export, out):
    rows = pd.read_csv(export)
    done = rows[rows["status"] == "done"]
    print(f"{export}: {len(rows)} jobs, {len(done)} done")
    print(done.groupby(["istar", "pattern"]).size().rename("jobs").to_string())
    fig, ax = plt.subplots(figsize=(6, 4))
    for pattern, group in done.groupby("pattern"):
        ax.scatter(group["re_measured"], group["istar"], label=f"pattern {pattern}", s=40)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("Re (measured)")
    ax.set_ylabel("I*")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(out)


def figure12(frame, names, scene, out):
    fig, axes = plt.subplots(4, 1, figsize=(7, 9), sharex=True)
    for n in names:
        axes[0].plot(frame["Y*"], frame[f"Z*_{n}"], label=n)
        axes[1].plot(frame["Y*"], frame[f"theta_{n}"], label=n)
        axes[2].plot(frame["Y*"], frame[f"phi_{n}"], label=n)
        axes[3].plot(frame["Y*"], frame[f"F_H*_{n}"], label=f"F_H* {n}")
    axes[3].plot(frame["Y*"], frame[f"F_L*_{names[0]}"], "k", lw=0.8, label="F_L*")
    for ax, label in zip(axes, ["(a) Z*", "(b) theta (deg)", "(c) phi (deg)", "(d) F_H*, F_L*"]):
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[3].legend(fontsize=8)
    axes[3].set_xlabel("Y*")
    fig.suptitle(scene["name"], fontsize=9)
    fig.tight_layout()
    fig.savefig(out)


def main():
    export, run, prefix = Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3]
    diagram(export, f"{prefix}-diagram.png")
    frame, names, scene = trajectory_frame(run)
    rows = check_against_run(frame, run)
    figure12(frame, names, scene, f"{prefix}-figure12.png")
    print(f"{run}: {rows} rows; Z*, theta, phi, F_H*, F_L* from trajectory.h5 agree with "
          f"observables.csv; wrote {prefix}-diagram.png and {prefix}-figure12.png")


if __name__ == "__main__":
    main()
