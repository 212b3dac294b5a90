#!/usr/bin/env bash
# Runs every gtest and rostest of the workspace and exits non-zero if any failed (colcon test alone
# exits 0 on failures, so the verdict comes from colcon test-result).
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$WS"
rm -rf build/colcon/*/test_results
# Sequential: rostests each start their own master, and the machine has two cores.
colcon test --merge-install --build-base build/colcon --install-base install --executor sequential \
  --event-handlers console_direct- console_cohesion+ summary+ ${HEXAPOD_COLCON_ARGS:-} || true
echo
echo "==================== test results ===================="
colcon test-result --test-result-base build/colcon --verbose > build/test-results.txt 2>&1
rc=$?
cat build/test-results.txt
# A runner's closing line: N passed, N failed.
summary=$(tail -n 1 build/test-results.txt)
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
