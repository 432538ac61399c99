#!/usr/bin/env bash
# SIGKILL, SIGTERM and SIGINT at random points of a run that writes a few
# MB, REPS times: after each, the CSV and the summary are each the previous
# complete file or the new complete one (compared byte for byte), or, after
# SIGINT, the complete pair of the cancelled run (check_pair.py), never a
# mix of old and new, and no temporary is left. A SIGKILL between the
# renames of the pair leaves a commit record (publish_record.hpp): the files
# are checked after the next hybridsim that reads the directory (arc stats)
# has finished the pair; such reps are counted as "finished by a reader".
# Usage: signals.sh HYBRIDSIM PYTHON [REPS]
python="$2"
checker="$(cd "$(dirname "$0")" && pwd)/check_pair.py"
FAULT_NAME=signals
source "$(dirname "$0")/fault_lib.sh"
reps="${3:-300}"
args=(run bouncing_ball --tspan 0,10 --jspan 0,40 --max-step 1e-4)

mkdir -p d
"$hybridsim" "${args[@]}" --out new.csv --summary new.json >/dev/null 2>&1 || { echo "reference run failed"; exit 1; }
"$hybridsim" run bouncing_ball --tspan 0,1 --out old.csv --summary old.json >/dev/null 2>&1
start=$(date +%s%N)
"$hybridsim" "${args[@]}" --out d/x.csv --summary d/x.json >/dev/null 2>&1
duration_ms=$((($(date +%s%N) - start) / 1000000 + 20))
echo "a run takes about $duration_ms ms, $(stat -c %s new.csv) bytes of CSV"

declare -A outcomes
signals=(KILL TERM INT)
for ((r = 0; r < reps; ++r)); do
  sig=${signals[$((r % 3))]}
  cp old.csv d/x.csv && cp old.json d/x.json
  "$hybridsim" "${args[@]}" --out d/x.csv --summary d/x.json >/dev/null 2>err &
  pid=$!
  sleep "$(awk -v r="$RANDOM" -v d="$duration_ms" 'BEGIN { printf "%.4f", r / 32767 * d / 1000 }')"
  kill -"$sig" "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  if ! only_files d x.csv x.json; then
    "$hybridsim" arc stats d/x.csv >/dev/null 2>&1
    outcomes["SIG$sig left records or temporaries, finished by a reader"]=$((${outcomes["SIG$sig left records or temporaries, finished by a reader"]:-0} + 1))
  fi
  csv=other json=other ok=0
  for v in old new; do
    cmp -s d/x.csv $v.csv && csv=$v
    cmp -s d/x.json $v.json && json=$v
  done
  if [[ $csv == other || $json == other || $csv != "$json" ]]; then
    # Only SIGINT may give a third pair: the solution so far, complete.
    if [[ $sig == INT && $csv == other && $json == other ]] && "$python" "$checker" d/x.csv d/x.json >why 2>&1; then
      csv=cancelled
    else
      ok=1
    fi
  fi
  only_files d x.csv x.json || ok=1
  outcomes["SIG$sig $csv"]=$((${outcomes["SIG$sig $csv"]:-0} + 1))
  record $ok "rep $r, SIG$sig: csv is $csv, summary is $json ($(cat why 2>/dev/null)), files: $(ls -A d | tr '\n' ' ')"
  rm -f why
done
for k in "${!outcomes[@]}"; do echo "  $k: ${outcomes[$k]}"; done | sort
finish signals
