"""The stability map of issue 37: for each collision operator and interpolation rule, the largest
cell Reynolds number (Re / d_eq; the smallest tau) at which a disk pair beside a side wall runs
20 000 steps. The case: the two-disk builder's pair (Fig 16's by default), released with its
axis 0.5 d_eq + its half-diagonal from the x_lo wall in a periodic section 8 d_eq tall, u_ref
0.04, float, gravity scaled to the target Re (the Reynolds controller), no tank force.

  stability_map.py OUT DEQ "OP:RULE ..." "RE ..." [--istar I] [--threads N] [--steps S]
                   [--set KEY=VALUE ...]   (more fidelity keys: refill=equilibrium, bulk_rate=0.5)

For each OP:RULE the Re are run in rising order until the first that does not finish (the
larger ones are then unstable too, and skipped); one row per run, then the map, on stdout."""
import argparse
import json
import math
import os
import subprocess
import sys

p = argparse.ArgumentParser()
p.add_argument("out")
p.add_argument("deq", type=float)
p.add_argument("combos")
p.add_argument("res")
p.add_argument("--istar", default="1.37e-1")
p.add_argument("--threads", default="1")
p.add_argument("--steps", type=int, default=20000)
p.add_argument("--u-ref", default="0.04")
p.add_argument("--height", type=float, default=8.0, help="section height in d_eq")
p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
               help="a fidelity key of the scene (repeatable); named in the run's name")
a = p.parse_args()
extra = {}
for kv in a.set:
    k, v = kv.split("=", 1)
    try:
        extra[k] = json.loads(v)
    except ValueError:
        extra[k] = v
bin_ = os.path.join(os.environ.get("SETTLER_BUILD", "build"), "cli", "settler")
os.makedirs(a.out, exist_ok=True)


def scene(op, rule, re):
    # The builder refuses tau below 0.501 (Re above 1000 at d_eq 12): build at a Re it takes
    # and set the viscosity and the controller's target (`settler run --force` runs it).
    built = min(re, 1000.0 * a.deq / 12.0)
    out = subprocess.run([bin_, "scene", "two-disk", "--istar", a.istar, "--re", str(built),
                          "--theta0", "60", "--d2", "2.82", "--deq", str(a.deq), "--u-ref",
                          a.u_ref, "--collision", op, "--interpolation", rule, "--steps",
                          str(a.steps), "--settle-cap", "1"], capture_output=True, text=True,
                         check=True).stdout
    s = json.loads(out)
    deq = a.deq
    s["fluid"]["viscosity"] = float(a.u_ref) * deq / re
    s["reynolds_control"]["target"] = re
    s["parameters"]["re"] = re
    nx, ny, nz = s["domain"]["cells"]
    ny = int(round(a.height * deq))
    s["domain"]["cells"] = [nx, ny, nz]
    s["tank_bottom"] = False
    s["parameters"]["tank_bottom"] = False
    lead = next(b for b in s["bodies"] if b["name"] == "leading")
    sh = lead["shape"]
    half_diag = 0.5 * math.hypot(sh["diameter"], sh.get("length", sh["diameter"]))
    x = 0.5 * deq + half_diag
    y0 = lead["position"][1]
    for b in s["bodies"]:
        b["position"][0] = x
        b["position"][1] = b["position"][1] - y0 + 0.3 * ny
    s["output"]["slices"] = []
    s["fidelity"].update(extra)
    return s


def run(op, rule, re):
    name = f"{op}-{rule}-deq{a.deq:g}-re{re:g}" + "".join(
        f"-{k}-{v}" for k, v in sorted(extra.items()))
    d = os.path.join(a.out, name)
    path = d + ".json"
    json.dump(scene(op, rule, re), open(path, "w"), indent=1)
    res = os.path.join(d, "result.json")
    if not os.path.exists(res):
        subprocess.run([bin_, "run", path, "--out", d, "--threads", a.threads, "--quiet",
                        "--force"], capture_output=True)
    try:
        r = json.load(open(res))
    except (OSError, ValueError):
        r = {"status": "no result"}
    tau = 0.5 + 3 * float(a.u_ref) * a.deq / re
    return name, tau, r


rows, best = [], {}
print("| run | tau | cell Re | status | where |", flush=True)
print("|---|---|---|---|---|", flush=True)
for combo in a.combos.split():
    op, rule = combo.split(":")
    for re in sorted(float(x) for x in a.res.split()):
        name, tau, r = run(op, rule, re)
        st = r.get("status")
        where = r.get("message", "") if st != "done" else f"Re {r.get('re_measured') or 0:.0f}"
        print(f"| {name} | {tau:.5f} | {re / a.deq:.0f} | {st} | {where[:160]} |", flush=True)
        if st != "done":
            break
        best[combo] = (re, tau)
print()
print(f"| operator:rule | d_eq {a.deq:g}: largest stable cell Re (tau) |")
print("|---|---|")
for combo in a.combos.split():
    b = best.get(combo)
    print(f"| {combo} | " + (f"{b[0] / a.deq:.0f} ({b[1]:.5f})" if b else "none") + " |")
