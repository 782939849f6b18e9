#!/usr/bin/env python3
"""Tables of bench/step-budget.sh's runs (docs/ACCURACY.md "Fewer steps per job").

  /usr/bin/python3 bench/step_budget.py OUT_DIR [SETTLER_BINARY]

u_ref: the settling disk's C_D and the pair's drag against the u_ref 0.04 run. The pair's drag of
a disk is its mean vertical hydrodynamic force over the second half of the run, made
dimensionless with its own mean fall speed there: F / (rho U^2 d_eq^2).
Run length: each highlighted point labelled whole and as it stood at half its requested steps
(settler classify --until), with the features the labels come from.
"""
import glob
import json
import os
import subprocess
import sys

import h5py
import numpy as np


def vertical_series(run):
    """Each disk's vertical hydrodynamic force and velocity over the run, leading first."""
    f = h5py.File(os.path.join(run, "trajectory.h5"), "r")
    for name in ("leading", "trailing"):
        g = f["bodies"][name]
        yield np.asarray(g["hydro_force"])[:, 1], np.asarray(g["velocity"])[:, 1]


def drag(fy, vy, deq, steps):
    return np.mean(fy[steps]) / (np.mean(vy[steps]) ** 2 * deq * deq)


def pair_drag(run, deq):
    return [drag(fy, vy, deq, slice(len(fy) // 2, None)) for fy, vy in vertical_series(run)]


def pair_drag_error(run, deq):
    """Each disk's drag's standard error, relative: the spread of the four quarters of the
    second half (a within-run error; chaos between runs is larger)."""
    out = []
    for fy, vy in vertical_series(run):
        q = [drag(fy, vy, deq, i) for i in np.array_split(np.arange(len(fy) // 2, len(fy)), 4)]
        out.append(np.std(q) / np.sqrt(len(q)) / np.mean(q))
    return out


def surface_speed(r):
    """An upper bound of the fastest surface speed, cells per step: the largest body speed plus
    the largest spin times the disk's radius (d_c / 2, d_c = d_eq (2 / (3 AR))^(1/3))."""
    s = r["stability"]
    p = r["parameters"]
    ar = p.get("aspect_ratio", 0.1)
    radius = p["deq"] * (2 / (3 * ar)) ** (1 / 3) / 2
    return s["max_body_speed"] + s["max_body_spin"] * radius


def uref_tables(out):
    path = os.path.join(out, "disk.jsonl")
    if os.path.exists(path):
        rows = [json.loads(l) for l in open(path) if l.strip()]
        print("\n| d_eq | Re_dc target | u_ref | Re_dc | C_D | C_D vs u_ref 0.04 | steps | seconds |")
        print("|---|---|---|---|---|---|---|---|")
        for r in sorted(rows, key=lambda r: (r["re_target"], r["u_ref"])):
            ref = [x for x in rows if x["re_target"] == r["re_target"] and x["u_ref"] == 0.04]
            rel = r["cd"] / ref[0]["cd"] - 1 if ref else float("nan")
            print(f"| {r['deq']:g} | {r['re_target']:g} | {r['u_ref']:g} | {r['re']:.2f} | "
                  f"{r['cd']:.4f} | {rel:+.2%} | {r['steps']} | {r['seconds']:.0f} |")
    runs = sorted(glob.glob(os.path.join(out, "pair-u*/result.json")))
    if not runs:
        return
    base = os.path.join(out, "pair-u0.04")
    print("\n| u_ref | Re | pattern | contacts | steps | ended by | drag leading / trailing | "
          "+- (within run) | vs u_ref 0.04 | surface | seconds |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for path in runs:
        run = os.path.dirname(path)
        r = json.load(open(path))
        deq = r["parameters"]["deq"]
        d = pair_drag(run, deq)
        e = pair_drag_error(run, deq)
        vs = "-"
        if os.path.exists(os.path.join(base, "trajectory.h5")):
            b = pair_drag(base, deq)
            vs = f"{d[0] / b[0] - 1:+.2%} / {d[1] / b[1] - 1:+.2%}"
        print(f"| {r['parameters']['u_ref']:g} | {r['re_measured']:.1f} | {r['pattern']} | "
              f"{r['contact_regime']} | {r['steps']} | {r['until_settled']['ended_by']} | "
              f"{d[0]:.3f} / {d[1]:.3f} | {e[0]:.1%} / {e[1]:.1%} | {vs} | "
              f"{surface_speed(r):.2f} | {r['seconds']:.0f} |")


def brief(c):
    conf = c.get("confidence", {})
    bodies = c.get("features", {}).get("bodies", [])
    amps = " / ".join(f"{b.get('theta_amplitude_deg', 0):.1f}" for b in bodies)
    contacts = len(c.get("features", {}).get("contact", {}).get("contacts", []))
    return (f"{c['pattern']} ({conf.get('pattern', 0):.2f}), {c['contact_regime']} "
            f"({conf.get('contact_regime', 0):.2f}), swing {amps} deg, {contacts} contacts")


def classify(binary, run, until=0):
    args = [binary, "classify", run] + (["--until", str(until)] if until else [])
    return json.loads(subprocess.run(args, capture_output=True, text=True, check=True).stdout)


def labels(c):
    return (str(c["pattern"]), c["contact_regime"])


def length_table(out, binary, confidence=0.6):
    runs = sorted(glob.glob(os.path.join(out, "length-*/result.json")))
    if not runs:
        return
    print("\n| point | Re | steps run (requested) | ended by | whole run | at half the requested "
          "steps | labels final from | an early end (least 0.5, confidence 0.6) at |")
    print("|---|---|---|---|---|---|---|---|")
    for path in runs:
        run = os.path.dirname(path)
        r = json.load(open(path))
        steps, done = r["steps_requested"], r["steps"]
        whole = classify(binary, run)
        part = classify(binary, run, steps // 2)
        # The checks an early-ending run would make: every 0.1 of the steps from 0.4 on.
        grid = [k for k in range(round(0.4 * steps), done + 1, max(1, round(0.1 * steps)))]
        checks = [(k, classify(binary, run, k)) for k in grid]
        final = labels(whole)
        stable_from = None
        for k, c in reversed(checks):
            if labels(c) != final:
                break
            stable_from = k
        early = None
        for (k0, c0), (k1, c1) in zip(checks, checks[1:]):
            if k1 < 0.5 * steps:
                continue
            if k1 >= steps:  # past its steps a run ends by the ordinary rule
                break
            conf = lambda c: min(c.get("confidence", {}).values() or [0])
            if (c0.get("settled") and c1.get("settled") and labels(c0) == labels(c1)
                    and conf(c0) >= confidence and conf(c1) >= confidence):
                early = f"{k1} ({k1 / steps:.1f} x steps): {labels(c1)[0]}, {labels(c1)[1]}"
                break
        print(f"| {os.path.basename(run)[7:]} | {r['re_measured']:.1f} | {done} ({steps}) | "
              f"{r['until_settled']['ended_by']} | {brief(whole)} | {brief(part)} | "
              f"{stable_from if stable_from else '-'} | {early or 'none before its steps'} |")


def main():
    out = sys.argv[1]
    binary = sys.argv[2] if len(sys.argv) > 2 else "build/cli/settler"
    uref_tables(out)
    length_table(out, binary)


if __name__ == "__main__":
    main()
