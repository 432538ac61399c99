#!/usr/bin/env bash
# hybridsim interrupted by SIGINT (Ctrl-C): the run stops, the solution so
# far is written (--out, --summary) and the exit status is 130.
# Usage: sigint_test.sh PATH/TO/hybridsim
set -uo pipefail
hybridsim="$1"
dir="$(mktemp -d "${TMPDIR:-/tmp}/hybridsim_sigint.XXXXXX")"
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; echo "--- stdout"; cat "$dir/stdout" 2>/dev/null; echo "--- stderr"; cat "$dir/stderr" 2>/dev/null; exit 1; }

# A run that would take days: restitution close to 1, huge spans.
"$hybridsim" run bouncing_ball --param restitution=0.999999 --tspan 0,1e9 --jspan 0,1000000000 \
  --out "$dir/run.csv" --summary "$dir/run.json" >"$dir/stdout" 2>"$dir/stderr" &
pid=$!
sleep 1
kill -0 "$pid" 2>/dev/null || fail "hybridsim ended before the signal"
kill -INT "$pid"
# A run that ignores SIGINT is killed after 60 s (and the test fails).
for ((i = 0; i < 600; ++i)); do
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.1
done
kill -0 "$pid" 2>/dev/null && { kill -KILL "$pid"; wait "$pid"; fail "SIGINT did not stop the run within 60 s"; }
wait "$pid"
status=$?

[[ $status -eq 130 ]] || fail "exit status $status, expected 130"
# 130 is also what a shell reports for a process killed by SIGINT: the
# message and the files show that hybridsim handled it.
grep -q "interrupted (SIGINT)" "$dir/stderr" || fail "no 'interrupted (SIGINT)' message on stderr"
[[ -s "$dir/run.csv" ]] || fail "the CSV is missing or empty"
[[ "$(head -n 1 "$dir/run.csv")" == "t,j,height,velocity" ]] || fail "the CSV has no header"
rows=$(wc -l <"$dir/run.csv")
[[ $rows -ge 3 ]] || fail "the CSV has only $rows lines"
grep -q '"termination": "cancelled"' "$dir/run.json" || fail "the summary does not say cancelled"
grep -q "termination  cancelled" "$dir/stdout" || fail "stdout does not report the termination"
echo "OK: exit 130 after SIGINT, $rows CSV lines, summary says cancelled"
