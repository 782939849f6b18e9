#!/usr/bin/python3
"""Every committed result row can be rebuilt (issue 40): no row of docs/results/*.json names a
commit from a dirty tree ("-dirty") or from outside a checkout ("unknown"). Such rows belong in
docs/results/superseded/ with the reason. Rows from before results named their code (no commit
key) are let through. Run by ctest as committed_rows_rebuildable.
"""
import glob
import json
import sys

bad = []
for path in sorted(glob.glob(f"{sys.argv[1]}/docs/results/*.json")):
    rows = json.load(open(path))
    if not isinstance(rows, list):
        continue
    for row in rows:
        commit = row.get("commit") if isinstance(row, dict) else None
        if commit is None:
            continue
        if commit == "unknown" or str(commit).endswith("-dirty"):
            bad.append(f"{path}: job {row.get('job')} names {commit}")
for b in bad:
    print(b)
print(f"{len(bad)} rows no commit rebuilds")
sys.exit(1 if bad else 0)
