#!/usr/bin/env python3
"""The Python client against a real `settler serve` on loopback (issue 40): submit a tiny sweep
with the token read from the state directory, wait with a progress bar, read the results as a
DataFrame and a trajectory through h5py, and get the service's own message on every refusal.

Run by ctest as python_client, with the package installed into a fresh venv (check_client.sh).
  test_client.py SETTLER_BINARY SCRATCH_DIR
"""
import io
import pathlib
import sys

import pandas as pd

from settler import Client, SettlerError

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from live_daemon import live_daemon  # noqa: E402

binary, scratch = sys.argv[1], pathlib.Path(sys.argv[2])
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAILED:", what)


with live_daemon(binary, scratch) as (url, state):
    client = Client(url, state=state)
    check(client.token and len(client.token) > 10, "the token is read from STATE/api-token")
    check(client.health()["ok"] is True, "health answers ok")

    sweep = {"settler_sweep": 1, "name": "tiny", "istar": [2.86e-2], "re": [30, 60],
             "fidelity": {"deq": 4},
             "run": {"steps": 300, "checkpoint_every": 100, "trajectory_every": 10}}
    reply = client.submit(sweep)
    check(reply["campaign"] == "tiny", f"submit names the campaign: {reply}")
    bar = io.StringIO()
    final = client.wait("tiny", progress=True, poll=0.5, timeout=300, out=bar)
    check(final["queued"] + final["running"] == 0, "wait returns once every job has ended")
    check("[" in bar.getvalue() and "2/2 jobs ended" in bar.getvalue(),
          f"the progress bar shows the jobs ended: {bar.getvalue()[-120:]!r}")
    check(any(c["campaign"] == "tiny" for c in client.campaigns()), "campaigns lists it")
    check(len(client.jobs(campaign="tiny")) == 2, "jobs lists its two jobs")

    df = client.results("tiny")
    check(isinstance(df, pd.DataFrame) and len(df) == 2, f"results: two rows\n{df}")
    check(set(df.state) == {"done"}, f"both done: {list(df.state)}")
    check(df.re_measured.notna().all() and (df.re_measured > 0).all(),
          f"measured Re: {list(df.re_measured)}")
    for column in ("pattern", "contact_regime", "pattern_confidence", "contact_confidence"):
        check(column in df.columns, f"results has {column}")

    t = client.trajectory(int(df.job.iloc[0]))
    check(len(t) >= 20 and "y_leading" in t.columns and "omega_z_trailing" in t.columns,
          f"trajectory: rows and columns per body: {len(t)} rows, {list(t.columns)[:8]}")
    check(t.y_leading.iloc[-1] < t.y_leading.iloc[0], "the leading disk fell")

    # Refusals carry the service's message and field.
    try:
        client.submit(dict(sweep, name="bad", re=[30, 1e6]))
        check(False, "a sweep with Re 1e6 is refused")
    except SettlerError as e:
        check(e.status == 400 and "re[1]" in (e.field or "") + e.message,
              f"400 naming sweep.re[1]: {e.status} {e.message} {e.field}")
    try:
        client.job(999)
        check(False, "job 999 does not exist")
    except SettlerError as e:
        check(e.status == 404 and "no job 999" in e.message, f"404: {e}")
    try:
        Client(url).submit(sweep)
        check(False, "submit without a token is refused by the client")
    except SettlerError as e:
        check(e.status == 401 and "give Client a token" in e.message, f"no token: {e}")
    try:
        Client(url, token="not-the-token").submit(sweep)
        check(False, "submit with a wrong token is refused by the service")
    except SettlerError as e:
        check(e.status == 401 and "token is wrong" in e.message,
              f"the service's 401 with its message: {e}")
    try:
        client.wait("no-such-campaign", progress=False, timeout=5)
        check(False, "waiting for an unknown campaign is refused")
    except SettlerError as e:
        check(e.status == 404 and "no campaign named" in e.message, f"404 for the wait: {e}")
    try:
        Client("http://127.0.0.1:1").health()
        check(False, "nothing listens on port 1")
    except SettlerError as e:
        check(e.status == 0 and "cannot reach" in e.message, f"unreachable: {e}")

print(f"{len(failures)} failures")
sys.exit(1 if failures else 0)
