"""Two runs of the same two-disk point side by side against the fall Y* (issue 36, stage c: a
refined run against a uniform one): the pair's planar quantities (D*, the pitches, the lateral
offset of the pair), what leaves the plane (X*, the yaw), the measured Re, and the labels, with
the largest and the RMS difference of each over the fall both runs reached.
  python3 bench/compare_fall.py RUN_A RUN_B [--svg OUT.svg] [--labels A.class.json B.class.json]
Each RUN is a run directory (observables.csv, result.json, scene.json)."""
import argparse
import json

import numpy as np
import pandas as pd


def load(run):
    d = pd.read_csv(run + "/observables.csv")
    res = json.load(open(run + "/result.json"))
    p = json.load(open(run + "/scene.json"))["parameters"]
    lead, trail = "leading", "trailing"
    q = pd.DataFrame({"Y*": d["Y*"], "D*": d["D*"]})
    q["dZ*"] = d[f"Z*_{trail}"] - d[f"Z*_{lead}"]
    for b in (lead, trail):
        q[f"theta_{b}"] = d[f"theta_{b}"]
        q[f"phi_{b}"] = d[f"phi_{b}"]
        q[f"X*_{b}"] = d[f"X*_{b}"]
    name = f"d_eq {p['deq']:g}" + (f" ({p['coarse_deq']:g} outside)" if "coarse_deq" in p else "")
    return q, res, name


PLANAR = ["D*", "dZ*", "theta_leading", "theta_trailing"]
OUT_OF_PLANE = ["X*_leading", "X*_trailing", "phi_leading", "phi_trailing"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--svg")
    ap.add_argument("--labels", nargs=2)
    args = ap.parse_args()
    (qa, ra, na), (qb, rb, nb) = load(args.a), load(args.b)
    top = min(qa["Y*"].max(), qb["Y*"].max())
    y = np.linspace(0.5, top, 400)
    at = lambda q, c: np.interp(y, q["Y*"], q[c])
    print(f"A: {args.a} ({na}), B: {args.b} ({nb}); compared over Y* 0.5..{top:.1f}")
    print(f"Re measured: A {ra.get('re_measured') or float('nan'):.1f}, "
          f"B {rb.get('re_measured') or float('nan'):.1f}; steps A {ra['steps']}, B {rb['steps']}")
    print(f"{'quantity':<16} {'A range':>17} {'B range':>17} {'max |A-B|':>10} {'rms':>8}")
    for c in PLANAR + OUT_OF_PLANE:
        a, b = at(qa, c), at(qb, c)
        print(f"{c:<16} {a.min():8.3f}..{a.max():<8.3f} {b.min():8.3f}..{b.max():<8.3f} "
              f"{np.abs(a - b).max():10.3g} {np.sqrt(np.mean((a - b) ** 2)):8.3g}")
    for name, q in (("A", qa), ("B", qb)):
        i = q["D*"].idxmin()
        print(f"{name}: least D* {q['D*'][i]:.3f} at Y* {q['Y*'][i]:.2f}")
    if args.labels:
        for name, path in zip("AB", args.labels):
            c = json.load(open(path))
            print(f"{name}: pattern {c.get('pattern')}, contact {c.get('contact_regime')}, "
                  f"confidence {c.get('confidence')}")
    if args.svg:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(2, 3, figsize=(12, 6.5), sharex=True)
        panels = [("D*", "D* (centre distance / d_eq)"), ("dZ*", "Z* trailing - leading"),
                  ("theta_leading", "pitch, leading (deg)"),
                  ("theta_trailing", "pitch, trailing (deg)"),
                  ("X*_leading", "X* leading (out of plane)"), ("phi_leading", "yaw, leading (deg)")]
        for k, (c, label) in enumerate(panels):
            a = ax.flat[k]
            a.plot(qa["Y*"], qa[c], lw=1.2, label=na)
            a.plot(qb["Y*"], qb[c], lw=1.0, ls="--", label=nb)
            a.set_ylabel(label)
            a.grid(alpha=0.3)
        for a in ax[1]:
            a.set_xlabel("Y* (fall / d_eq)")
        ax.flat[0].legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(args.svg)
        print(f"figure: {args.svg}")


if __name__ == "__main__":
    main()
