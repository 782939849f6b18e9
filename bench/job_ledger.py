#!/usr/bin/env python3
"""The ledger of a d_eq 16 two-disk job (issue 16; docs/PERFORMANCE.md).

  /usr/bin/python3 bench/job_ledger.py [HALF_SPEED_JSON] [SETTLER_BINARY]

Seconds per job = the job's least steps (the scene builder's, for the Figure 12 point) x the
coupled step's time measured by bench/half-speed.sh (`bench coupled --deq 16`, float and half in
alternating rounds of one run). Today's default is float, u_ref 0.04, the x walls in the
boundary pass: its step is the measured coupled step with the fluid step in the sweep replaced
by the same run's fluid step with the walls in the pass. The presets' cell updates come from
the same builder, so the two factors (steps, seconds per update) are both measured.
"""
import json
import subprocess
import sys

POINT = ["--istar", "5.97e-3", "--re", "100", "--theta0", "60", "--d2", "2.82"]


def job_steps(binary, *args):
    out = subprocess.run([binary, "scene", "two-disk", *POINT, *args], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)["run"]["steps"]


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "docs/results/half-speed.json"
    binary = sys.argv[2] if len(sys.argv) > 2 else "build/cli/settler"
    rows = [r for r in json.load(open(path)) if r["kind"] == "coupled"]
    today_steps = job_steps(binary, "--deq", "16", "--u-ref", "0.04")
    preset_steps = job_steps(binary, "--preset", "finer")
    print(f"steps per job: today's default {today_steps} (u_ref 0.04), preset finer {preset_steps}")
    print("\n| round | today's step ms | float step ms | half step ms | walls | storage | steps "
          "| job at finer's steps, half | the same in float |")
    print("|---|---|---|---|---|---|---|---|---|")
    by_round = {}
    for r in rows:
        by_round.setdefault(r["round"], {})[r["precision"]] = r
    for k in sorted(by_round):
        f, h = by_round[k].get("float"), by_round[k].get("half")
        if not f or not h:
            continue
        today = f["coupled_step_ms"] - f["fluid_step_ms"] + f["fluid_step_pass_ms"]
        walls = today / f["coupled_step_ms"]
        storage = f["coupled_step_ms"] / h["coupled_step_ms"]
        steps = today_steps / preset_steps
        job_float = preset_steps * f["coupled_step_ms"] / (today_steps * today)
        job_half = preset_steps * h["coupled_step_ms"] / (today_steps * today)
        print(f"| {k} | {today:.2f} | {f['coupled_step_ms']:.2f} | {h['coupled_step_ms']:.2f} | "
              f"{walls:.2f} | {storage:.2f} | {steps:.2f} | {job_half:.2f} of today's | "
              f"{job_float:.2f} of today's |")


if __name__ == "__main__":
    main()
