#!/usr/bin/env bash
# Two runs with different results on the same --out and --summary at the
# same time, REPS times: both succeed, and the pair left is one run's CSV
# with the same run's summary (byte for byte), never a mix, never
# interleaved bytes. Usage: concurrent.sh HYBRIDSIM [REPS]
FAULT_NAME=concurrent
source "$(dirname "$0")/fault_lib.sh"
reps="${2:-30}"
a=(run bouncing_ball --x0 1,0 --tspan 0,5 --jspan 0,200 --max-step 1e-3)
b=(run bouncing_ball --x0 2,0 --tspan 0,5 --jspan 0,200 --max-step 1e-3)
"$hybridsim" "${a[@]}" --out a.csv --summary a.json >/dev/null || exit 1
"$hybridsim" "${b[@]}" --out b.csv --summary b.json >/dev/null || exit 1
mkdir d
for ((r = 0; r < reps; ++r)); do
  rm -f d/*
  "$hybridsim" "${a[@]}" --out d/x.csv --summary d/x.json >/dev/null 2>erra &
  pa=$!
  "$hybridsim" "${b[@]}" --out d/x.csv --summary d/x.json >/dev/null 2>errb &
  pb=$!
  wait $pa
  sa=$?
  wait $pb
  sb=$?
  ok=0
  { [[ $sa -eq 0 && $sb -eq 0 ]] && { { cmp -s d/x.csv a.csv && cmp -s d/x.json a.json; } ||
    { cmp -s d/x.csv b.csv && cmp -s d/x.json b.json; }; } && only_files d x.csv x.json; } || ok=1
  record $ok "rep $r: exits $sa, $sb; csv a? $(cmp -s d/x.csv a.csv && echo y) b? $(cmp -s d/x.csv b.csv && echo y); json a? $(cmp -s d/x.json a.json && echo y) b? $(cmp -s d/x.json b.json && echo y)"
done
finish concurrent
