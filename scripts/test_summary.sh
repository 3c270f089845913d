#!/usr/bin/env bash
# Summarizes the JUnit results of `catkin_make run_tests` with
# catkin_test_results and prints "N passed, M failed" (test cases) last.
# Exit status: 0 only when there are results and nothing failed.
set -uo pipefail
dir="$1"
if [[ ! -d "$dir" ]]; then
  echo "no test results in $dir"
  echo "0 passed, 1 failed"
  exit 1
fi
out=$(catkin_test_results --verbose "$dir" 2>&1)
rc=$?
# Show the result files with failures, then catkin's own summary line.
echo "$out" | grep -E '\.xml: [0-9]+ tests' | grep -vE ' 0 errors, 0 failures' || true
summary=$(echo "$out" | grep '^Summary:' | tail -1)
echo "$summary"
read -r tests errors failures skipped < <(echo "$summary" |
  sed -E 's/Summary: ([0-9]+) tests, ([0-9]+) errors, ([0-9]+) failures, ([0-9]+) skipped.*/\1 \2 \3 \4/')
if [[ -z "${tests:-}" || ! "$tests" =~ ^[0-9]+$ ]]; then
  echo "0 passed, 1 failed"
  exit 1
fi
failed=$((errors + failures))
passed=$((tests - failed - skipped))
if ((tests == 0)); then failed=1; fi
echo "${passed} passed, ${failed} failed"
if ((failed > 0 || rc != 0)); then exit 1; fi
exit 0
