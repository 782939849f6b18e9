#!/usr/bin/env python3
"""Executes examples/analysis.ipynb against a real `settler serve` on loopback (issue 40), with
nbclient and Debian's ipykernel, in the venv where the client is installed. Fails on any cell's
error, and unless the notebook drew its two figures.
  run_notebook.py SETTLER_BINARY NOTEBOOK SCRATCH_DIR
"""
import os
import pathlib
import sys

import nbclient
import nbformat

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from live_daemon import live_daemon  # noqa: E402

binary, notebook, scratch = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
with live_daemon(binary, scratch) as (url, state):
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
