"""Scenes and report of bench/small-domain.sh: where a small domain's step goes, per unit of work.

  small_domain.py scenes OUT   write the three scene documents
  small_domain.py report OUT   the table from OUT/<scene>-{new,old}-<round>/result.json
"""
import json
import statistics
import sys
from pathlib import Path

WALLS = {f"{a}_{s}": "wall" for a in "xyz" for s in ("lo", "hi")}
SCENES = {
    "box-sphere-d12": {"cells": [72, 120, 72], "diameter": 12, "steps": 300},
    "box-sphere-d24": {"cells": [72, 120, 72], "diameter": 24, "steps": 300},
    "stream-sphere-d8": {"cells": [48, 24, 24], "diameter": 8, "steps": 1000},
}


def scene(name, spec):
    n = spec["cells"]
    doc = {"settler_scene": 1, "name": name, "domain": {"cells": n},
           "run": {"steps": spec["steps"]}, "output": {"trajectory_every": 10}}
    if name.startswith("box"):
        doc["fluid"] = {"viscosity": 0.05}
        doc["boundaries"] = WALLS
        doc["gravity"] = [0, -2e-5, 0]
        doc["bodies"] = [{"name": "sphere", "density": 1.5, "motion": "free",
                          "shape": {"kind": "sphere", "diameter": spec["diameter"]},
                          "position": [n[0] / 2, 0.75 * n[1], n[2] / 2]}]
    else:
        doc["fluid"] = {"viscosity": 0.016}
        doc["boundaries"] = {"x_lo": {"kind": "velocity_inlet", "velocity": [0.04, 0, 0]},
                             "x_hi": {"kind": "pressure_outlet", "delta_rho": 0}}
        doc["bodies"] = [{"name": "sphere", "density": 1, "motion": "fixed",
                          "shape": {"kind": "sphere", "diameter": spec["diameter"]},
                          "position": [n[0] / 3, n[1] / 2 + 0.1, n[2] / 2 + 0.2]}]
    return doc


def effects(run_dir):
    r = json.loads((run_dir / "result.json").read_text())
    return r["steps"], {e["name"]: e for e in r["effects"]}


def report(out):
    print("| scene | code | effect | ms per step | work per step | ns per unit | / sweep |")
    print("|---|---|---|---|---|---|---|")
    for name, spec in SCENES.items():
        cells = spec["cells"][0] * spec["cells"][1] * spec["cells"][2]
        for code in ("old", "new"):
            runs = sorted(out.glob(f"{name}-{code}-*"))
            if not runs:
                continue
            steps, _ = effects(runs[0])
            _, latest = effects(sorted(out.glob(f"{name}-new-*"))[0])  # work counts
            names = [n for n in effects(runs[0])[1] if n != "gravity_buoyancy"]
            ms = {n: statistics.median(effects(d)[1][n]["seconds"] for d in runs) * 1e3 / steps
                  for n in names}
            sweep = ms.get("collide_stream", float("nan"))
            for n in names:
                rep = latest.get(n, {}).get("report") or {}
                if n == "collide_stream":
                    work, unit = cells, f"{cells} cells"
                elif "links" in rep and "runs" in rep:
                    work, unit = rep["links"], f"{rep['links']} wall links ({rep['runs']} runs)"
                elif "links" in rep:
                    work = rep["links"]
                    unit = f"{rep['links']} body links, {rep.get('solid_cells', 0)} solid cells"
                else:
                    work, unit = None, "-"
                per = f"{ms[n] * 1e6 / work:.2f}" if work else "-"
                print(f"| {name} | {code} | {n} | {ms[n]:.3f} | {unit} | {per} | "
                      f"{ms[n] / sweep:.2f} |")


def main():
    mode, out = sys.argv[1], Path(sys.argv[2])
    if mode == "scenes":
        for name, spec in SCENES.items():
            (out / f"{name}.json").write_text(json.dumps(scene(name, spec), indent=1))
    else:
        report(out)


if __name__ == "__main__":
    main()
