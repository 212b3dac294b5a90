#!/usr/bin/env bash
# Runs every gtest and rostest of the workspace and exits non-zero if any failed (colcon test alone
# exits 0 on failures, so the verdict comes from colcon test-result).
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$WS"
# With HEXAPOD_COLCON_ARGS="--packages-select a b", only those packages' results are cleared and judged.
selected=()
if [[ ${HEXAPOD_COLCON_ARGS:-} == *--packages-select* ]]; then
  read -r -a selected <<<"${HEXAPOD_COLCON_ARGS#*--packages-select}"
fi
if ((${#selected[@]})); then
  for p in "${selected[@]}"; do rm -rf "build/colcon/$p/test_results"; done
else
  rm -rf build/colcon/*/test_results
fi
# Sequential: rostests each start their own master, and the machine has two cores.
colcon test --base-paths src --merge-install --build-base build/colcon --install-base install --executor sequential \
  --event-handlers console_direct- console_cohesion+ summary+ ${HEXAPOD_COLCON_ARGS:-} || true
echo
echo "==================== test results ===================="
results=$(mktemp)
if ((${#selected[@]})); then
  rc=0
  for p in "${selected[@]}"; do
    colcon test-result --test-result-base "build/colcon/$p" --verbose >>"$results" 2>&1 || rc=1
  done
  # one summary over the selected packages
  awk '/^Summary:/ {t+=$2; e+=$4; f+=$6; s+=$8; next} {print} END {printf "Summary: %d tests, %d errors, %d failures, %d skipped\n", t, e, f, s}' \
    "$results" >"$results.sum" && mv "$results.sum" "$results"
else
  colcon test-result --test-result-base build/colcon --verbose >"$results" 2>&1
  rc=$?
fi
cat "$results"
[[ -z ${selected[*]:-} ]] && cp "$results" build/test-results.txt
# A runner's closing line: N passed, N failed.
summary=$(tail -n 1 "$results")
rm -f "$results"
tests=$(sed -nE 's/^Summary: ([0-9]+) tests, ([0-9]+) errors, ([0-9]+) failures, ([0-9]+) skipped.*/\1 \2 \3 \4/p' <<<"$summary")
if [[ -z $tests ]]; then
  echo "no test results found"
  echo "0 passed, 1 failed"
  exit 1
fi
read -r total errors failures skipped <<<"$tests"
failed=$((errors + failures))
passed=$((total - failed - skipped))
if ((total == 0)); then rc=1; failed=1; fi
echo "${passed} passed, ${failed} failed, ${skipped} skipped"
exit $rc
