#!/usr/bin/env bash
# settler report on a real state (issue 40): a tiny campaign run by settler serve, the daemon
# stopped, then `settler report --pdf`. Checks the HTML (both panels, a card per job, nothing
# fetched from outside) and the PDF with poppler: a page per card at least, each card's title at
# the top of a page (the page breaks), and page 1 rendered to an image (pdftoppm).
#   check_report.sh SETTLER_BINARY SCRATCH_DIR
set -euo pipefail
bin=$1 scratch=$2
rm -rf "$scratch"
mkdir -p "$scratch"
cat > "$scratch/tiny.json" <<'JSON'
{"settler_sweep": 1, "name": "tiny", "istar": [2.86e-2], "re": [30, 60],
 "fidelity": {"deq": 4}, "run": {"steps": 300, "checkpoint_every": 100, "trajectory_every": 10}}
JSON
state=$scratch/state
"$bin" serve --state "$state" --port 0 --cores 2 --submit "$scratch/tiny.json" > "$scratch/serve.log" 2>&1 &
pid=$!
trap 'kill "$pid" 2> /dev/null || true' EXIT
for _ in $(seq 300); do
  sleep 0.5
  # (before the daemon has made its store, status refuses: not finished either)
  left=$("$bin" status --state "$state" --json 2> /dev/null | /usr/bin/python3 -c '
import json, sys
c = [x for x in json.load(sys.stdin)["campaigns"] if x["campaign"] == "tiny"]
print(1 if not c else c[0]["queued"] + c[0]["running"])' 2> /dev/null || echo 1)
  [ "$left" = 0 ] && break
done
[ "$left" = 0 ] || { echo "the tiny campaign did not finish"; cat "$scratch/serve.log"; exit 1; }
kill -TERM "$pid"
wait "$pid" || true
out=$scratch/report
"$bin" report --state "$state" --out "$out" --pdf
fail() { echo "FAILED: $*"; exit 1; }
html=$out/index.html
grep -q "(a) falling patterns" "$html" || fail "no pattern panel"
grep -q "(b) contact regimes" "$html" || fail "no contact panel"
[ "$(grep -o 'class="card"' "$html" | wc -l)" = 2 ] || fail "not one card per job"
grep -q "Agreement with the paper" "$html" || fail "no agreement section"
grep -q "What the runs cost" "$html" || fail "no cost table"
! grep -Eq '(src|href)="(https?:)?//' "$html" || fail "the report fetches something from outside"
pages=$(pdfinfo "$out/report.pdf" | sed -n 's/^Pages: *//p')
[ "$pages" -ge 3 ] || fail "$pages pages: the diagram's and one per card at least"
for job in 1 2; do
  found=0
  for p in $(seq 1 "$pages"); do
    pdftotext -f "$p" -l "$p" "$out/report.pdf" "$out/page.txt"
    first=$(grep -v '^\s*$' "$out/page.txt" | head -1 || true)
    case "$first" in "Job $job: "*) found=1 ;; esac
  done
  [ "$found" = 1 ] || fail "job $job's card does not start a page"
done
pdftoppm -f 1 -l 1 -r 40 -png -singlefile "$out/report.pdf" "$out/page"
[ "$(stat -c %s "$out/page.png")" -gt 5000 ] || fail "page 1 did not render"
# The diagram's points link to the cards, within the document.
grep -q 'href="#job-1"' "$html" || fail "the diagram's points do not link to the cards"
echo "report: $pages pages, 2 cards"
