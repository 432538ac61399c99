#!/usr/bin/env bash
# hybridsim interrupted by SIGINT (Ctrl-C): the run stops, the solution so
# far is written (--out, --summary) and the exit status is 130.
# Usage: sigint_test.sh PATH/TO/hybridsim
set -uo pipefail
hybridsim="$1"
dir="$(mktemp -d "${TMPDIR:-/tmp}/hybridsim_sigint.XXXXXX")"
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; echo "--- stdout"; cat "$dir/stdout" 2>/dev/null; echo "--- stderr"; cat "$dir/stderr" 2>/dev/null; exit 1; }

# interrupt NAME HEADER ARGS...: start a run that would take days, send
# SIGINT after 1 s, and check the exit status, the message and the files.
interrupt() {
  local name="$1" header="$2"
  shift 2
  "$hybridsim" "$@" --out "$dir/$name.csv" --summary "$dir/$name.json" >"$dir/stdout" 2>"$dir/stderr" &
  local pid=$!
  sleep 1
  kill -0 "$pid" 2>/dev/null || fail "$name: hybridsim ended before the signal"
  kill -INT "$pid"
  # A run that ignores SIGINT is killed after 60 s (and the test fails).
  for ((i = 0; i < 600; ++i)); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  kill -0 "$pid" 2>/dev/null && { kill -KILL "$pid"; wait "$pid"; fail "$name: SIGINT did not stop the run within 60 s"; }
  wait "$pid"
  local status=$?
  [[ $status -eq 130 ]] || fail "$name: exit status $status, expected 130"
  # 130 is also what a shell reports for a process killed by SIGINT: the
  # message and the files show that hybridsim handled it.
  grep -q "interrupted (SIGINT)" "$dir/stderr" || fail "$name: no 'interrupted (SIGINT)' message on stderr"
  [[ -s "$dir/$name.csv" ]] || fail "$name: the CSV is missing or empty"
  [[ "$(head -n 1 "$dir/$name.csv")" == "$header" ]] || fail "$name: the CSV has no header"
  rows=$(wc -l <"$dir/$name.csv")
  [[ $rows -ge 3 ]] || fail "$name: the CSV has only $rows lines"
  grep -q '"termination": "cancelled"' "$dir/$name.json" || fail "$name: the summary does not say cancelled"
  grep -q "termination  cancelled" "$dir/stdout" || fail "$name: stdout does not report the termination"
  echo "OK: $name: exit 130 after SIGINT, $rows CSV lines, summary says cancelled"
}

# Event-driven (CVODE): restitution close to 1, huge spans.
interrupt cvode "t,j,height,velocity" run bouncing_ball --param restitution=0.999999 --tspan 0,1e9 --jspan 0,1000000000
# Moreau time-stepping: 1e13 steps (cancelled through MoreauOptions::progress).
# Its 1e10 kept samples (480 GB) would be refused before the run by the
# 4 GiB memory budget (memory_budget.hpp): raised, for a run that is never
# meant to end.
interrupt moreau "t,j,sigma,phi,v" run pid-coulomb --solver moreau --dt 1e-4 --tspan 0,1e9 --sample-every 1000 \
  --memory-budget 1000000000000000
