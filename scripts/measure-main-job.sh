#!/usr/bin/env bash
# Runs the main job as a newcomer gets it (`settler serve` on examples/default-campaign.json, all
# cores, a fresh state) and writes what it found, together, so the README cannot promise other
# figures than the code gives (issue 40):
#   docs/results/default-campaign.csv, .json    the rows (settler export)
#   docs/results/main-job/summary.json  wall time, cores, commit, SIMD target, agreement
#   README.md                                   the block between the main-job markers
# The build must be of a clean commit: rows from a dirty tree name no commit that rebuilds them.
#   bash scripts/measure-main-job.sh   (after bash scripts/build.sh; about 3 min on 2 cores)
# ctest readme_figures holds the README's block to the summary.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/cli/settler
py=/usr/bin/python3
version=$("$bin" --version)
commit=$(sed -n 's/^settler [^ ]* (\(.*\))$/\1/p' <<< "$version" | head -1)
simd=$(sed -n 's/^SIMD target \([^ ]*\).*/\1/p' <<< "$version" | head -1)
case "$commit" in
  "" | unknown | *-dirty)
    echo "measure-main-job: $bin was built from '${commit:-?}', not a clean commit: commit," \
      "rebuild (bash scripts/build.sh) and run again" >&2
    exit 1
    ;;
esac
if [ -n "$(git status --porcelain --untracked-files=no)" ]; then
  echo "measure-main-job: the tree has uncommitted changes; commit them and rebuild first" >&2
  exit 1
fi
state=$(mktemp -d /tmp/settler-main-job.XXXXXX)
pid=
trap '[ -n "$pid" ] && kill "$pid" 2> /dev/null; rm -rf "$state"' EXIT
cores=$(nproc)
start=$(date +%s.%N)
"$bin" serve --state "$state" --port 0 --submit examples/default-campaign.json \
  > "$state/serve.log" 2>&1 &
pid=$!
# Until every job of the campaign has ended (done, diverged, failed or cancelled).
while :; do
  sleep 2
  kill -0 "$pid" 2> /dev/null || { cat "$state/serve.log" >&2; exit 1; }
  left=$("$bin" status --state "$state" --json 2> /dev/null | "$py" -c '
import json, sys
c = [x for x in json.load(sys.stdin)["campaigns"] if x["campaign"] == "default"]
print(1 if not c else c[0]["queued"] + c[0]["running"])' 2> /dev/null || echo 1)
  [ "$left" = 0 ] && break
done
end=$(date +%s.%N)
kill -TERM "$pid"
wait "$pid" || true
"$bin" export --state "$state" --format csv --out docs/results/default-campaign.csv
"$bin" export --state "$state" --format json --out docs/results/default-campaign.json
"$bin" diagram --compare paper --state "$state" --json > "$state/compare.json"
mkdir -p docs/results/main-job
"$py" - "$state/compare.json" "$start" "$end" "$cores" "$commit" "$simd" <<'PY'
import json, re, sys
compare, start, end, cores, commit, simd = sys.argv[1:]
c = json.load(open(compare))["totals"]
rows = json.load(open("docs/results/default-campaign.json"))
summary = {
    "what": "the main job (scripts/run-main.sh) as measured by scripts/measure-main-job.sh",
    "commit": commit,
    "simd_target": simd,
    "cores": int(cores),
    "seconds": round(float(end) - float(start), 1),
    "jobs": len(rows),
    "labelled": sum(1 for r in rows if r["pattern"] != "unclassified"),
    "patterns": c["patterns"],
    "contact_regimes": c["contact_regimes"],
}
json.dump(summary, open("docs/results/main-job/summary.json", "w"), indent=1)
open("docs/results/main-job/summary.json", "a").write("\n")
s = summary
minutes, secs = divmod(round(s["seconds"]), 60)
p, r = s["patterns"], s["contact_regimes"]
block = (
    f"Measured on {s['cores']} cores (SIMD target {s['simd_target']}, commit {s['commit']}):"
    f" the six jobs took {minutes} min {secs} s; {s['labelled']} of {s['jobs']} points labelled;"
    f" contact regimes agree with the paper on {r['agree']} of {r['compared']} comparisons,"
    f" patterns on {p['agree']} of {p['compared']} ({p['low_confidence']['compared']} of them"
    " of low confidence: the nearest Table C1 row, since d_eq 6 is a survey resolution)."
    " The rows: `docs/results/default-campaign.csv`."
)
readme = open("README.md").read()
begin, finish = "<!-- main-job figures -->", "<!-- end of main-job figures -->"
if begin not in readme or finish not in readme:
    sys.exit("measure-main-job: README.md lacks the main-job markers")
head, rest = readme.split(begin, 1)
_, tail = rest.split(finish, 1)
open("README.md", "w").write(head + begin + "\n" + block + "\n" + finish + tail)
print(block)
PY
