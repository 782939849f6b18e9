#!/usr/bin/env python3
"""The figures of docs/WRITING-SCENES.md from the runs of examples/scenes/*.json.

    bash bench/scene-examples.sh            # runs the four scenes (~1 min on one core), then this
    python3 bench/scene_examples.py DIR     # DIR holds one run directory per scene

Each figure is held against a published or analytic value: the settling sphere against the
Schiller-Naumann drag law, the sphere in a stream likewise, the sphere driven towards a wall
against Brenner's (1961) exact series, the sphere held in a Couette flow against Stokes'
torque on a sphere held still in simple shear, 4 pi mu a^3 gamma_dot.
"""
import csv
import json
import math
import sys
from pathlib import Path


def result(d):
    return json.loads((d / "result.json").read_text())


def rows(d):
    with open(d / "observables.csv") as f:
        return list(csv.DictReader(f))


def schiller_naumann(re):
    return 24 / re * (1 + 0.15 * re ** 0.687)


def brenner(h_over_a, terms=60):
    """Brenner's exact drag factor for a sphere approaching a plane wall (h: centre to wall)."""
    al = math.acosh(h_over_a)
    s = 0.0
    for n in range(1, terms):
        num = 2 * math.sinh((2 * n + 1) * al) + (2 * n + 1) * math.sinh(2 * al)
        den = 4 * math.sinh((n + 0.5) * al) ** 2 - (2 * n + 1) ** 2 * math.sinh(al) ** 2
        s += n * (n + 1) / ((2 * n - 1) * (2 * n + 3)) * (num / den - 1)
    return 4.0 / 3.0 * math.sinh(al) * s


def settling_si(d):
    r = result(d)
    scene = json.loads((d / "scene.json").read_text())
    si = r["si"]
    u = si["settling_speed_m_per_s"]
    nu = si["kinematic_viscosity_m2_per_s"]
    body = scene["bodies"][0]
    frame = r["si_frame"]
    dia = body["shape"]["diameter"] * frame["dx_m"]
    rho_ratio = body["density"]
    g = 9.81
    # Terminal speed where Schiller-Naumann's drag balances the buoyant weight.
    lo, hi = 1e-6, 10.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        re = mid * dia / nu
        drag = schiller_naumann(re) * 0.5 * mid * mid * math.pi * dia * dia / 4
        weight = (rho_ratio - 1) * g * math.pi * dia ** 3 / 6
        lo, hi = (mid, hi) if drag < weight else (lo, mid)
    print(f"sphere settling in a closed box (SI): {u * 1000:.2f} mm/s at Re {r['re_measured']:.2f};"
          f" Schiller-Naumann in unbounded fluid {lo * 1000:.2f} mm/s (ratio {u / lo:.3f});"
          f" mass drift {r['mass_drift']:.2e} per cell over {r['steps']} steps"
          f" ({si['simulated_seconds']:.2f} s simulated)")


def stream(d):
    r = result(d)
    b = next(iter(r["flow"]["bodies"].values()))
    re = b["reynolds"]
    print(f"sphere in a stream: Re {re:.1f}, C_D {b['C_D']:.3f} (Schiller-Naumann"
          f" {schiller_naumann(re):.3f}, ratio {b['C_D'] / schiller_naumann(re):.3f}),"
          f" C_L {b['C_L_mean']:.1e} (rms {b['C_L_rms']:.1e}), St {b['strouhal']}")


def toward_wall(d):
    r = result(d)
    scene = json.loads((d / "scene.json").read_text())
    b = scene["bodies"][0]
    a = b["shape"]["diameter"] / 2
    u = abs(b["velocity"][2])
    mu = scene["fluid"]["viscosity"]
    stokes = 6 * math.pi * mu * a * u
    table = rows(d)
    box = None
    print("sphere driven towards a wall: gap/a, force / 6 pi mu a U, Brenner, ratio (box factor"
          " removed)")
    for want in (2.0, 1.5, 1.0, 0.5, 0.3, 0.2, 0.1):
        best = min(table, key=lambda row: abs(float(row["z_sphere"]) - a - want * a))
        gap = float(best["z_sphere"]) - a
        if abs(gap - want * a) > 0.5:
            continue
        f = float(best["Fz_sphere"]) / stokes
        exact = brenner(1 + gap / a)
        if box is None:
            box = f / exact
        print(f"  {gap / a:5.2f}  {f:8.3f}  {exact:8.3f}  {f / exact / box:6.3f}")
    print(f"  (box factor {box:.3f} at the first gap; mass drift {r['mass_drift']:.2e} per cell)")


def couette(d):
    scene = json.loads((d / "scene.json").read_text())
    b = scene["bodies"][0]
    a = b["shape"]["diameter"] / 2
    mu = scene["fluid"]["viscosity"]
    faces = scene["boundaries"]
    ny = scene["domain"]["cells"][1]
    shear = (faces["y_hi"]["velocity"][0] - faces["y_lo"]["velocity"][0]) / ny
    table = rows(d)
    tz = sum(float(row["Tz_sphere"]) for row in table[len(table) // 2:]) / (len(table) - len(table) // 2)
    exact = -4 * math.pi * mu * a ** 3 * shear
    print(f"sphere held in a Couette flow: torque {tz:.4f}, Stokes -4 pi mu a^3 gamma"
          f" {exact:.4f} (ratio {tz / exact:.3f}; walls {ny / (2 * a):.1f} radii apart)")


def main():
    base = Path(sys.argv[1] if len(sys.argv) > 1 else "scene-examples")
    for name, f in (("sphere-settling-si", settling_si), ("sphere-in-stream", stream),
                    ("sphere-toward-wall", toward_wall), ("couette-sphere", couette)):
        if (base / name / "result.json").exists():
            f(base / name)
        else:
            print(f"{name}: no run in {base / name}")


if __name__ == "__main__":
    main()
