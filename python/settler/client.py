"""The settler service's HTTP API (docs/WEB.md) from Python: one method per thing a script does.

Reads are open; writes (submit, cancel) need the token the daemon keeps in STATE/api-token,
given directly or read from the state directory. Every refusal of the service raises a
SettlerError with its status, its message and the field it names.
"""

import http.client
import io
import json
import pathlib
import sys
import time
import urllib.error
import urllib.parse
import urllib.request

import h5py
import numpy as np
import pandas as pd


class SettlerError(Exception):
    """A request the service refused (status 4xx/5xx) or could not be reached (status 0)."""

    def __init__(self, status, message, field=None):
        super().__init__(f"{status}: {message}" + (f" (field {field})" if field else ""))
        self.status, self.message, self.field = status, message, field


class Client:
    def __init__(self, url="http://127.0.0.1:8080", token=None, state=None, timeout=30):
        """url: the service; token: for writes, or read from STATE/api-token when state is given."""
        self.url = url.rstrip("/")
        self.timeout = timeout
        if token is None and state is not None:
            path = pathlib.Path(state) / "api-token"
            if path.exists():
                token = path.read_text().strip()
        self.token = token

    # --- transport -------------------------------------------------------------------------

    def _request(self, method, path, body=None, params=None, raw=False):
        url = self.url + path
        if params:
            url += "?" + urllib.parse.urlencode({k: v for k, v in params.items() if v is not None})
        data = None if body is None else json.dumps(body).encode()
        headers = {"Accept": "application/json"}
        if data is not None:
            headers["Content-Type"] = "application/json"
        if self.token and method != "GET":
            headers["Authorization"] = "Bearer " + self.token
        request = urllib.request.Request(url, data=data, method=method, headers=headers)
        try:
            with urllib.request.urlopen(request, timeout=self.timeout) as response:
                payload = response.read()
        except urllib.error.HTTPError as e:
            text = e.read().decode(errors="replace")
            try:
                doc = json.loads(text)
            except ValueError:
                doc = None
            if isinstance(doc, dict) and "error" in doc:
                raise SettlerError(e.code, doc["error"], doc.get("field")) from None
            raise SettlerError(e.code, text or str(e.reason)) from None
        except urllib.error.URLError as e:
            raise SettlerError(0, f"cannot reach {self.url}: {e.reason}") from None
        except (OSError, http.client.HTTPException) as e:  # a timeout, a reset, a cut reply
            raise SettlerError(0, f"{method} {path}: the connection failed: {e}") from None
        if raw:
            return payload
        try:
            return json.loads(payload)
        except ValueError:
            raise SettlerError(0, f"{method} {path}: the reply is not JSON") from None

    # --- the service -------------------------------------------------------------------------

    def health(self):
        return self._request("GET", "/api/v1/health")

    def submit(self, sweep):
        """Queues a sweep (a dict, or the path of a sweep JSON file); returns the service's reply
        (the campaign, its id, how many jobs were new and the cost estimate)."""
        if isinstance(sweep, (str, pathlib.Path)):
            sweep = json.loads(pathlib.Path(sweep).read_text())
        if not self.token:
            raise SettlerError(401, "submit writes: give Client a token or the state directory")
        return self._request("POST", "/api/v1/campaigns", body=sweep)

    def cancel(self, campaign):
        return self._request("POST", f"/api/v1/campaigns/{urllib.parse.quote(campaign, safe='')}/cancel")

    def campaigns(self):
        """Every campaign with its counts by state, progress and ETA."""
        return self._request("GET", "/api/v1/campaigns")["campaigns"]

    def campaign(self, name):
        return self._request("GET", f"/api/v1/campaigns/{urllib.parse.quote(name, safe='')}")

    def jobs(self, campaign=None, state=None):
        return self._request("GET", "/api/v1/jobs", params={"campaign": campaign, "state": state})

    def job(self, job):
        return self._request("GET", f"/api/v1/jobs/{int(job)}")

    def wait(self, campaign, progress=True, poll=2.0, timeout=None, out=sys.stderr):
        """Blocks until every job of the campaign has ended; with progress, a bar on `out`.
        Returns the campaign's final counts; raises SettlerError on a timeout (seconds)."""
        start = time.monotonic()
        while True:
            try:
                c = self.campaign(campaign)
            except SettlerError as e:
                # A daemon restarting (unreachable, or 5xx for a moment) is waited out; a
                # refusal (an unknown campaign: 404) is not.
                if e.status != 0 and e.status < 500:
                    raise
                if timeout is not None and time.monotonic() - start > timeout:
                    raise
                time.sleep(poll)
                continue
            left = c["queued"] + c["running"]
            if progress:
                ended = c["jobs"] - left
                bar = "#" * round(30 * c["progress"])
                eta = c.get("eta_seconds")
                eta_text = f", ETA {eta / 60:.1f} min" if left and eta else ""
                out.write(f"\r{campaign} [{bar:<30}] {ended}/{c['jobs']} jobs ended{eta_text}  ")
                out.flush()
            if left == 0:
                if progress:
                    out.write("\n")
                return c
            if timeout is not None and time.monotonic() - start > timeout:
                raise SettlerError(0, f"{campaign}: {left} jobs still queued or running after "
                                      f"{timeout} s")
            time.sleep(poll)

    def results(self, campaign=None):
        """One row per job: its point, state, labels with their confidences and measured Re."""
        points = self._request("GET", "/api/v1/diagram", params={"campaign": campaign})["points"]
        columns = ["job", "istar", "re", "theta0", "d2", "state", "re_measured", "pattern",
                   "pattern_confidence", "contact_regime", "contact_confidence", "re_on_target"]
        df = pd.DataFrame([{k: p.get(k) for k in columns} for p in points], columns=columns)
        # pattern is 1..10, or "unclassified": kept as given, with a numeric column beside it.
        df["pattern_number"] = pd.to_numeric(df["pattern"], errors="coerce").astype("Int64")
        return df

    def artifact(self, job, name):
        """The bytes of one file of a job's directory (see artifacts(job) for the list)."""
        return self._request("GET", f"/api/v1/jobs/{int(job)}/artifacts/{name}", raw=True)

    def artifacts(self, job):
        return self._request("GET", f"/api/v1/jobs/{int(job)}/artifacts")

    def trajectory(self, job):
        """The job's trajectory.h5 as a DataFrame: step and time, then per body its position,
        velocity, angular velocity and orientation (columns like x_leading, omega_z_trailing)."""
        data = self.artifact(job, "trajectory.h5")
        with h5py.File(io.BytesIO(data), "r") as f:
            bodies = f["bodies"]
            frame = {}
            for name in bodies:
                g = bodies[name]
                if not frame:
                    frame["step"] = np.asarray(g["step"])
                    frame["time"] = np.asarray(g["time"])
                for key, parts in (("position", "xyz"), ("velocity", ("u", "v", "w")),
                                   ("angular_velocity", ("omega_x", "omega_y", "omega_z")),
                                   ("orientation", ("qw", "qx", "qy", "qz"))):
                    values = np.asarray(g[key])
                    for i, part in enumerate(parts):
                        frame[f"{part}_{name}"] = values[:, i]
        return pd.DataFrame(frame)
