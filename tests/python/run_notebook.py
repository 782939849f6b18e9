#!/usr/bin/env python3
"""Executes examples/analysis.ipynb against a real `settler serve` on loopback (issue 40), with
nbclient and Debian's ipykernel, in the venv where the client is installed. Fails on any cell's
error, and unless the notebook drew its two figures.
  run_notebook.py SETTLER_BINARY NOTEBOOK SCRATCH_DIR
"""
import os
import pathlib
import re
import shutil
import subprocess
import sys
import time

import nbclient
import nbformat

binary, notebook, scratch = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
shutil.rmtree(scratch, ignore_errors=True)
scratch.mkdir(parents=True)
state = scratch / "state"
log = open(scratch / "serve.log", "w")
daemon = subprocess.Popen([binary, "serve", "--state", str(state), "--port", "0", "--cores", "2"],
                          stdout=log, stderr=subprocess.STDOUT)
try:
    url, deadline = None, time.time() + 30
    while url is None and time.time() < deadline and daemon.poll() is None:
        m = re.search(r"(http://127\.0\.0\.1:\d+)/", (scratch / "serve.log").read_text())
        url = m.group(1) if m else None
        time.sleep(0.2)
    if url is None:
        sys.exit("the daemon did not start: " + (scratch / "serve.log").read_text())
    os.environ["SETTLER_URL"], os.environ["SETTLER_STATE"] = url, str(state)
    nb = nbformat.read(notebook, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                                     resources={"metadata": {"path": str(scratch)}})
    client.execute()  # raises CellExecutionError with the cell and its traceback
    nbformat.write(nb, scratch / "analysis.executed.ipynb")
    for figure in ("notebook-diagram.png", "notebook-trajectory.png"):
        if not (scratch / figure).stat().st_size > 1000:
            sys.exit(f"the notebook did not draw {figure}")
    print("executed", len(nb.cells), "cells; figures in", scratch)
finally:
    daemon.terminate()
    try:
        daemon.wait(timeout=60)
    except subprocess.TimeoutExpired:
        daemon.kill()
