"""A real `settler serve` on loopback for the Python tests: started on a free port with a fresh
state directory, its address read from its log, stopped (TERM, then KILL) on leaving."""
import contextlib
import pathlib
import re
import shutil
import subprocess
import time


@contextlib.contextmanager
def live_daemon(binary, scratch):
    """Yields (url, state) of a daemon with its state in scratch/state, its log scratch/serve.log."""
    scratch = pathlib.Path(scratch)
    shutil.rmtree(scratch, ignore_errors=True)
    scratch.mkdir(parents=True)
    state, log_path = scratch / "state", scratch / "serve.log"
    with open(log_path, "w") as log:
        daemon = subprocess.Popen(
            [binary, "serve", "--state", str(state), "--port", "0", "--cores", "2"],
            stdout=log, stderr=subprocess.STDOUT)
    try:
        url, deadline = None, time.time() + 30
        while url is None and time.time() < deadline and daemon.poll() is None:
            m = re.search(r"(http://127\.0\.0\.1:\d+)/", log_path.read_text())
            url = m.group(1) if m else None
            time.sleep(0.2)
        if url is None:
            raise RuntimeError("the daemon did not start: " + log_path.read_text())
        yield url, state
    finally:
        daemon.terminate()
        try:
            daemon.wait(timeout=60)
        except subprocess.TimeoutExpired:
            daemon.kill()
