#!/usr/bin/env bash
# Throwing plugins (faults contained, hybrid/model_error.hpp): the plugin
# tests/plugins/faulty_model_plugin.cpp throws from its flow map, jump map,
# flow set, initial-state check (and, for Moreau, its smooth flow) at many
# points, as a std::runtime_error, `throw 42`, an InvalidArgument and a
# std::bad_alloc, through cvode, odeint and moreau. Every case: exit 0,
# termination model_error with the exception's message on stdout and in the
# summary, and the CSV ending where the throw point says:
#   flow, set (x' = 1, jumps x -> 0 at t = 1, 2, ...): the last sample is
#     before the throw time T and at most --max-step (0.1) before it (the
#     step that threw started there); T = 0: x0 alone;
#   jump: the first jump at or after T (t = ceil(T), jumps at the integers)
#     throws: the last sample is its pre-jump point (ceil(T), ceil(T) - 1);
#   moreau (dt 0.01): step k evaluates f at tau_k = k dt, so the last sample
#     is at ceil(T / dt) dt;
#   check: the model's InvalidArgument is its refusal (exit 2, one line),
#     anything else a model_error of x0 alone;
#   several x0: the throwing one ends with model_error, the others reach t;
#   hybridsim check, a set's atom or the certificate's binding: verdict
#     model_error before any sample (exit 1);
#   a relay model's |x|_A, after the solution: the summary's dist_A_error.
# Usage: throwing_plugin.sh HYBRIDSIM PLUGIN
FAULT_NAME=throwing_plugin
plugin="$(realpath "$2")"
source "$(dirname "$0")/fault_lib.sh"
hs() { "$hybridsim" --plugin "$plugin" "$@"; }

message_of() {  # KIND PLACE
  case "$1" in
    std) echo "test-faulty: the $2 threw" ;;
    int) echo "the model threw a non-standard exception" ;;
    invalid_argument) echo "test-faulty: the $2 threw InvalidArgument" ;;
    bad_alloc) echo "std::bad_alloc" ;;
  esac
}

# last_row_is AWK_CONDITION: the CSV's last row (t, j, x) satisfies it.
last_row_is() {
  tail -n 1 faulty.csv | awk -F, -v rows="$(($(wc -l <faulty.csv) - 1))" "{ t = \$1; j = \$2; x = \$3; exit !($1) }"
}

# run_case DESCRIPTION MESSAGE AWK_CONDITION ARGS...: exit 0, model_error
# with MESSAGE on stdout and in the summary, the CSV's last row as said.
run_case() {
  local what="$1" message="$2" condition="$3"
  shift 3
  rm -f faulty.csv faulty.json
  hs run "$@" --out faulty.csv --summary faulty.json >out 2>err
  local status=$? ok=0
  [[ $status -eq 0 ]] || ok=1
  grep -qF "termination  model_error ($message)" out || ok=1
  grep -qF '"termination": "model_error"' faulty.json 2>/dev/null || ok=1
  [[ -s faulty.csv ]] && last_row_is "$condition" || ok=1
  record $ok "$what: exit $status, $(head -c 300 out | tr '\n' '|') $(tr '\n' '|' <err) last: $(tail -n 1 faulty.csv 2>/dev/null)"
}

kinds=(std int invalid_argument bad_alloc)
for solver in cvode odeint; do
  for kind in "${kinds[@]}"; do
    common=(test-faulty --solver "$solver" --param "kind=$kind" --tspan 0,10 --max-step 0.1)
    for T in 0.35 1.5 2.55 4.05 7.3 9.95; do
      run_case "$solver flow $kind T=$T" "$(message_of "$kind" "flow map")" "t < $T && t >= $T - 0.1" \
        "${common[@]}" --param where=flow --param "throw_at=$T"
    done
    for T in 0.35 1.5 2.55 4.05 7.3 8.95; do  # (the jump at t = 10 is past TSPAN)
      k=$(awk -v T="$T" 'BEGIN { k = int(T); if (k < T) k++; print k }')
      run_case "$solver jump $kind T=$T" "$(message_of "$kind" "jump map")" \
        "j == $k - 1 && t > $k - 1e-9 && t < $k + 1e-9 && x > 1 - 1e-9" \
        "${common[@]}" --param where=jump --param "throw_at=$T"
    done
    run_case "$solver flow $kind T=0" "$(message_of "$kind" "flow map")" "rows == 1 && t == 0" \
      "${common[@]}" --param where=flow --param throw_at=0
    # C's atom reads x only: x = t before the first jump at x = jump_at.
    for X in 0.35 0.55 0.95; do
      run_case "$solver set $kind x=$X" "$(message_of "$kind" "flow set")" "t < $X && t >= $X - 0.1" \
        "${common[@]}" --param where=set --param "throw_x=$X"
    done
    for X in 2.55 7.3; do
      run_case "$solver set $kind x=$X, no jumps" "$(message_of "$kind" "flow set")" "t < $X && t >= $X - 0.1" \
        "${common[@]}" --param where=set --param "throw_x=$X" --param jump_at=100
    done
    run_case "$solver set $kind at x0" "$(message_of "$kind" "flow set")" "rows == 1 && t == 0" \
      "${common[@]}" --param where=set --param throw_x=0
  done
done

# The initial-state check: InvalidArgument refuses x0 (exit 2, one line).
for kind in std int bad_alloc; do
  run_case "check $kind" "$(message_of "$kind" "initial-state check")" "rows == 1 && t == 0 && x == 2" \
    test-faulty --param where=check --param "kind=$kind" --param throw_x=1 --x0 2
done
hs run test-faulty --param where=check --param kind=invalid_argument --param throw_x=1 --x0 2 >out 2>err
status=$?
[[ $status -eq 2 ]] && one_error_line err "initial-state check threw InvalidArgument"
record $? "check invalid_argument: exit $status, $(tr '\n' '|' <err)"

# Moreau, dt = 0.01: the last sample at ceil(T / dt) dt.
for kind in "${kinds[@]}"; do
  for T in 0 0.555 2.555; do
    last=$(awk -v T="$T" 'BEGIN { k = int(T / 0.01 + 1e-9); if (k * 0.01 < T - 1e-12) k++; printf "%.2f", k * 0.01 }')
    run_case "moreau $kind T=$T" "$(message_of "$kind" "flow map")" "t > $last - 1e-9 && t < $last + 1e-9" \
      test-faulty-relay --solver moreau --dt 0.01 --tspan 0,5 --param "kind=$kind" --param "throw_at=$T"
  done
done

# Several x0: x0 = 5 is past throw_x = 4 (its flow throws at once), 0 and
# 0.5 stay below it on [0, 3].
for solver in cvode odeint; do
  for kind in "${kinds[@]}"; do
    rm -f faulty.*
    hs run test-faulty --solver "$solver" --param where=flow --param "kind=$kind" --param throw_x=4 \
      --param jump_at=10 --tspan 0,3 --x0 0 --x0 5 --x0 0.5 --threads 2 --out faulty.csv --summary faulty.json >out 2>err
    status=$?
    ok=0
    [[ $status -eq 0 ]] || ok=1
    grep -q '^  0: t_reached' out && grep -q '^  1: model_error' out && grep -q '^  2: t_reached' out || ok=1
    [[ $(grep -c '"termination": "model_error"' faulty.json) -eq 1 ]] || ok=1
    [[ $(wc -l <faulty.1.csv) -eq 2 ]] || ok=1
    record $ok "ensemble $solver $kind: exit $status, $(tr '\n' '|' <out) $(tr '\n' '|' <err)"
  done
done
# User code outside any solution or sample. hybridsim check: the sets'
# atoms while C and D are sampled (where=set, throw_x = 0.5 is inside the
# certificate's box [0, 2]) and the certificate's binding (where=bind):
# exit 1, verdict model_error with the message and no sample checked; the
# model's InvalidArgument is its refusal (exit 2, one line).
for where in set bind; do
  place=$([[ $where == set ]] && echo "flow set" || echo "certificate binding")
  for kind in std int bad_alloc; do
    hs check test-faulty --lyapunov Vfaulty --param "where=$where" --param "kind=$kind" --param throw_x=0.5 \
      --samples 100 >out 2>err
    status=$?
    ok=0
    [[ $status -eq 1 && ! -s err ]] || ok=1
    grep -qF '"verdict": "model_error"' out && grep -qF "\"model_error\": \"$(message_of "$kind" "$place")\"" out || ok=1
    grep -qF '"samples": 0' out || ok=1
    record $ok "check, $where throws $kind: exit $status, $(tr '\n' '|' <out) $(tr '\n' '|' <err)"
  done
  hs check test-faulty --lyapunov Vfaulty --param "where=$where" --param kind=invalid_argument --param throw_x=0.5 \
    --samples 100 >out 2>err
  status=$?
  [[ $status -eq 2 ]] && one_error_line err "$place threw InvalidArgument"
  record $? "check, $where throws invalid_argument: exit $status, $(tr '\n' '|' <err)"
done

# A relay model's |x|_A (where=distance), evaluated for the summary after
# the solution: the solution stands (t_reached, exit 0), the summary has
# dist_A_end null and the message as dist_A_error, stdout says so.
for kind in std int bad_alloc; do
  rm -f faulty.*
  hs run test-faulty-relay --solver moreau --dt 0.01 --tspan 0,1 --param where=distance --param "kind=$kind" \
    --out faulty.csv --summary faulty.json >out 2>err
  status=$?
  ok=0
  [[ $status -eq 0 ]] || ok=1
  grep -qF 'termination  t_reached' out || ok=1
  grep -qF "dist_A_end   none: the model's |x|_A threw ($(message_of "$kind" "attractor distance"))" out || ok=1
  grep -qF '"dist_A_end": null' faulty.json && grep -qF "\"dist_A_error\": \"$(message_of "$kind" "attractor distance")\"" faulty.json || ok=1
  [[ $(wc -l <faulty.csv) -gt 100 ]] || ok=1  # t in [0, 1] at dt 0.01: 101 samples and the header
  record $ok "distance throws $kind: exit $status, $(tr '\n' '|' <out) $(tr '\n' '|' <err)"
done

# The same |x|_A throwing only where v >= 2, from x0 = (0, 5), without --out:
# the default x0 (0, 1) says the model has an attractor, so the run keeps
# only what it reports and asks |x|_A at every sample, from x0 on. The
# throw at x0 ends that solution with model_error and x0 kept (before the
# fix the arc was empty and the summary read past its end); x0 = (0, 1)
# beside it never reaches v >= 2 and completes.
for kind in std int bad_alloc; do
  rm -f faulty.*
  hs run test-faulty-relay --solver moreau --dt 0.01 --tspan 0,1 --param where=distance --param "kind=$kind" \
    --param throw_v=2 --x0 0,5 --summary faulty.json >out 2>err
  status=$?
  ok=0
  [[ $status -eq 0 ]] || ok=1
  grep -qF "termination  model_error ($(message_of "$kind" "attractor distance"))" out || ok=1
  grep -qF 'end (t, j)   (0, 0)' out && grep -qF 'x_end        {"tau":0.0,"v":5.0}' out || ok=1
  record $ok "distance throws $kind at x0, no --out: exit $status, $(tr '\n' '|' <out) $(tr '\n' '|' <err)"
  hs run test-faulty-relay --solver moreau --dt 0.01 --tspan 0,1 --param where=distance --param "kind=$kind" \
    --param throw_v=2 --x0 0,5 --x0 0,1 --summary faulty.json >out 2>err
  status=$?
  ok=0
  [[ $status -eq 0 ]] || ok=1
  grep -q '^  0: model_error, 0 jumps, ends at (t, j) = (0, 0)' out && grep -q '^  1: t_reached' out || ok=1
  record $ok "distance throws $kind at one of two x0, no --out: exit $status, $(tr '\n' '|' <out) $(tr '\n' '|' <err)"
done

finish throwing_plugin
