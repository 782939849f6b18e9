#!/usr/bin/env bash
# The seams of issue 18, checked on the source tree (a test in ctest):
#  - the store owns its SQL: nothing outside orchestrator/store.* calls the store's database
#    (tests may, through Store::db_for_tests());
#  - job states have one name table (orchestrator/job_state.hpp; run statuses in
#    engine/run/run_status.hpp): no state name as a string literal elsewhere in the code, the
#    SQL migrations, docs and tests excepted;
#  - an undecided label has one spelling, analysis::kUnclassified (engine/analysis/labels.hpp):
#    the word is not written as a literal elsewhere in the code;
#  - one way to assemble a run (issue 39): a step loop (scene::StepLoop) is built by
#    engine/scene/simulation.cpp alone, and nothing outside engine/ moves bodies beside a fluid
#    step; validation, benchmarks and tests build scenes and run scene::Simulation. The one
#    exception is the coupler's refill unit test (tests/body/test_refill.cpp), which moves a
#    body once between two coupler updates to read what the refill wrote.
set -uo pipefail
cd "$(dirname "$0")/.."
fail=0
code=(engine orchestrator cli web validation bench)
hits=$(grep -rnE '(db_for_tests|\.db\(\)|->db\(\))' --include=*.cpp --include=*.hpp "${code[@]}" |
       grep -v '^orchestrator/store\.')
if [ -n "$hits" ]; then
  echo "the store's database used outside orchestrator/store.*:"; echo "$hits"; fail=1
fi
hits=$(grep -rnE "[\"'](queued|running|done|diverged|failed|cancelled|interrupted|killed|lost)[\"']" \
         --include=*.cpp --include=*.hpp --include=*.js --include=*.html "${code[@]}" |
       grep -vE '^(orchestrator/job_state\.hpp|engine/run/run_status\.hpp):' |
       grep -vE '^[^:]+:[0-9]+:\s*//')
if [ -n "$hits" ]; then
  echo "job-state or run-status names written as literals (use name_of and the tables):"
  echo "$hits"; fail=1
fi
hits=$(grep -rnE '"unclassified"' --include=*.cpp --include=*.hpp "${code[@]}" |
       grep -vE '^engine/analysis/labels\.(hpp|cpp):' | grep -vE '^[^:]+:[0-9]+:\s*//')
if [ -n "$hits" ]; then
  echo "the undecided label written as a literal (use analysis::kUnclassified):"
  echo "$hits"; fail=1
fi
hits=$(grep -rnE "[\"'](enduring|multiple|single)[\"']" \
         --include=*.cpp --include=*.hpp --include=*.js --include=*.html "${code[@]}" |
       grep -vE '^engine/analysis/labels\.(hpp|cpp):' | grep -vE '^[^:]+:[0-9]+:\s*//')
if [ -n "$hits" ]; then
  echo "contact regimes written as literals (use analysis::ContactRegime and name_of):"
  echo "$hits"; fail=1
fi
hits=$(grep -rnE '"(trajectory\.h5|result\.json|observables\.csv|scene\.json|checkpoint\.h5|bodies\.h5|trajectory\.xmf|progress\.json)"' \
         --include=*.cpp --include=*.hpp "${code[@]}" |
       grep -vE '^engine/io/run_directory\.hpp:' | grep -vE '^[^:]+:[0-9]+:\s*//')
if [ -n "$hits" ]; then
  echo "a run directory's file names written as literals (use io::RunDirectory):"
  echo "$hits"; fail=1
fi
# result.json is read and written as a run::RunRecord (engine/run/run_record.cpp) only: the
# job page reads its bytes through the web's file guard, the hard cases scan its bytes for NaN.
hits=$(grep -rnE 'RunDirectory[^;]*\.result\(\)|\brun\.result\(\)' --include=*.cpp --include=*.hpp "${code[@]}" |
       grep -vE '^engine/run/run_record\.cpp:|^web/pages\.cpp:|^validation/hard_cases\.cpp:' |
       grep -vE '^[^:]+:[0-9]+:\s*//')
if [ -n "$hits" ]; then
  echo "result.json opened outside engine/run/run_record.cpp (use run::read_run_record):"
  echo "$hits"; fail=1
fi
# A StepLoop constructed: a declaration with arguments (template arguments deduced or not) or a
# temporary. A reference to a simulation's own loop (sim.loop()) is not one.
ctor='\bStepLoop(<[^>]*>)?[[:space:]]+[A-Za-z_][A-Za-z0-9_]*[[:space:]]*[({]|\bStepLoop(<[^>]*>)?[({]'
hits=$(grep -rnE "$ctor" --include=*.cpp --include=*.hpp "${code[@]}" tests |
       grep -vE '^engine/scene/(effect\.hpp|effects\.(hpp|cpp)|simulation\.(hpp|cpp)):' |
       grep -vE '^[^:]+:[0-9]+:\s*//')
if [ -n "$hits" ]; then
  echo "a step loop assembled outside engine/scene/simulation.cpp (build a scene and run scene::Simulation):"
  echo "$hits"; fail=1
fi
for f in $(grep -rlE '(\.|->)advance\(' --include=*.cpp --include=*.hpp orchestrator cli web \
             validation bench tests); do
  [ "$f" = tests/body/test_refill.cpp ] && continue
  if grep -qE '(\.step\(\)|collide_stream\(|BodyCoupler<)' "$f"; then
    echo "$f: moves bodies beside the fluid by hand (build a scene and run scene::Simulation)"
    fail=1
  fi
done
if ! out=$(python3 scripts/long_functions.py 5); then
  echo "more functions over 80 lines than the five allowed (split one before adding one):"
  echo "$out"; fail=1
fi
[ $fail -eq 0 ] && echo "layers: the store owns its SQL; state names, contact regimes, the undecided label and a run directory's files come from their tables; result.json is a RunRecord; one step loop, scene::Simulation's"
exit $fail
