#!/usr/bin/python3
"""The README's main-job figures are the ones scripts/measure-main-job.sh measured (issue 40).

The block between README.md's main-job markers must be what the script writes from
docs/results/main-job/summary.json, and the summary must agree with the committed rows
(docs/results/default-campaign.json): the same commit on every row, a clean one, as many jobs and
labelled points, and the same agreement as `settler diagram --compare paper` gives on those rows
(so that neither can be edited alone). Run by ctest as readme_figures; prints what differs and
exits 1.
  check_readme_figures.py SOURCE_DIR [SETTLER_BINARY]
"""
import json
import re
import subprocess
import sys

root = sys.argv[1]
readme = open(f"{root}/README.md").read()
summary = json.load(open(f"{root}/docs/results/main-job/summary.json"))
rows = json.load(open(f"{root}/docs/results/default-campaign.json"))
problems = []

m = re.search(r"<!-- main-job figures -->\n(.*?)\n<!-- end of main-job figures -->", readme, re.S)
if not m:
    sys.exit("README.md: the main-job markers are missing")
block = m.group(1)
s, p, r = summary, summary["patterns"], summary["contact_regimes"]
minutes, secs = divmod(round(s["seconds"]), 60)
expected = {
    "cores": f"Measured on {s['cores']} cores",
    "simd target": f"SIMD target {s['simd_target']}",
    "commit": f"commit {s['commit']}",
    "time": f"the six jobs took {minutes} min {secs} s",
    "labelled": f"{s['labelled']} of {s['jobs']} points labelled",
    "contact regimes": f"contact regimes agree with the paper on {r['agree']} of {r['compared']}",
    "patterns": f"patterns on {p['agree']} of {p['compared']} ({p['low_confidence']['compared']}",
}
for what, text in expected.items():
    if text not in block:
        problems.append(f"README's {what}: expected '{text}' from the summary, the block says: {block}")

commits = {row.get("commit") for row in rows}
if commits != {s["commit"]}:
    problems.append(f"the rows name commits {sorted(map(str, commits))}, the summary {s['commit']}")
if any(row.get("rebuildable") is not True for row in rows):
    problems.append("a committed default-campaign row is not rebuildable (a dirty or unknown build)")
if len(rows) != s["jobs"]:
    problems.append(f"{len(rows)} rows against the summary's {s['jobs']} jobs")
labelled = sum(1 for row in rows if row["pattern"] != "unclassified")
if labelled != s["labelled"]:
    problems.append(f"{labelled} labelled rows against the summary's {s['labelled']}")

if len(sys.argv) > 2:
    cmp = json.loads(subprocess.run(
        [sys.argv[2], "diagram", "--compare", "paper", "--results",
         f"{root}/docs/results/default-campaign.json", "--json"],
        check=True, capture_output=True, text=True).stdout)["totals"]
    for panel in ("patterns", "contact_regimes"):
        if cmp[panel] != s[panel]:
            problems.append(f"{panel}: the rows score {cmp[panel]}, the summary says {s[panel]}")

for problem in problems:
    print(problem)
sys.exit(1 if problems else 0)
