#!/usr/bin/python3
"""Every committed result can be rebuilt (issue 40): nothing under docs/results/ (but its
superseded/ folder) names a commit from a dirty tree ("-dirty"), from outside a checkout
("unknown") or an empty one. It reads the exports' rows (*.json arrays: `commit`, and
`rebuildable` where present), single results (*.json objects: `code.commit`) and JSON lines
(*.jsonl). Such results belong in docs/results/superseded/ with the reason. Results from before
they named their code (no commit) are let through. Run by ctest as committed_rows_rebuildable.
"""
import json
import pathlib
import sys

root = pathlib.Path(sys.argv[1]) / "docs" / "results"


def commits_of(doc):
    """(where, commit, rebuildable) of each result a document holds."""
    if isinstance(doc, list):
        for row in doc:
            if isinstance(row, dict):
                yield from commits_of(row)
    elif isinstance(doc, dict):
        if "commit" in doc or "rebuildable" in doc:
            yield f"job {doc.get('job')}", doc.get("commit"), doc.get("rebuildable")
        elif isinstance(doc.get("code"), dict):
            yield "result", doc["code"].get("commit"), None


bad = []
for path in sorted(root.rglob("*.json*")):
    if "superseded" in path.relative_to(root).parts or path.suffix not in (".json", ".jsonl"):
        continue
    text = path.read_text()
    docs = [json.loads(l) for l in text.splitlines() if l.strip()] if path.suffix == ".jsonl" \
        else [json.loads(text)]
    for doc in docs:
        for where, commit, rebuildable in commits_of(doc):
            if rebuildable is False or (commit is not None and (
                    commit in ("", "unknown") or str(commit).endswith("-dirty"))):
                bad.append(f"{path.relative_to(root)}: {where} names {commit!r}")
for b in bad:
    print(b)
print(f"{len(bad)} results no commit rebuilds")
sys.exit(1 if bad else 0)
