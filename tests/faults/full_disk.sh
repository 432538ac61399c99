#!/usr/bin/env bash
# A full disk at every point of a write: the LD_PRELOAD shim lets N bytes
# reach regular files and then fails with ENOSPC (N swept from 0 past the
# size of all outputs), or fails fsync. Each command must then either
# succeed with the new complete files (N large enough) or exit 2 with one
# error line naming the file, the previous files intact and no temporary
# left. Usage: full_disk.sh HYBRIDSIM SHIM.so
shim="$(realpath "$2")"
FAULT_NAME=full_disk
source "$(dirname "$0")/fault_lib.sh"

printf 't,j,x\n0,0,1\n' >old.csv
printf '{"old": true}\n' >old.json

# sweep NAME FILES -- ARGS...: the outputs FILES (in folder d/) of
# `hybridsim ARGS`, which writes them.
sweep() {
  local name="$1"
  shift
  local files=()
  while [[ "$1" != "--" ]]; do files+=("$1"); shift; done
  shift
  rm -rf d ref && mkdir d ref
  "$hybridsim" "$@" >/dev/null 2>ref.err || { record 1 "$name: the reference run failed: $(cat ref.err)"; return; }
  local total=0 f
  for f in "${files[@]}"; do cp "d/$f" "ref/$f"; total=$((total + $(stat -c %s "d/$f"))); done
  # Every byte count up to 8 (the first write), then about 25 points up to
  # past the total (the last write, the summary after the CSV).
  local points=($(seq 0 8) $(seq 9 $(((total + 24) / 25 + 1)) $((total + 4096))))
  local n mode
  for mode in bytes fsync; do
    for n in "${points[@]}"; do
      [[ $mode == fsync && $n -gt 0 ]] && break
      rm -rf d && mkdir d
      for f in "${files[@]}"; do cp "old.${f##*.}" "d/$f"; done
      if [[ $mode == bytes ]]; then
        env LD_PRELOAD="$shim" HYBRID_FAULT_BYTES="$n" "$hybridsim" "$@" >/dev/null 2>err
      else
        env LD_PRELOAD="$shim" HYBRID_FAULT_FSYNC=1 "$hybridsim" "$@" >/dev/null 2>err
      fi
      local status=$? ok=0
      if [[ $status -eq 0 ]]; then
        for f in "${files[@]}"; do cmp -s "d/$f" "ref/$f" || ok=1; done
      else
        [[ $status -eq 2 ]] && one_error_line err "No space left on device" || ok=1
        for f in "${files[@]}"; do cmp -s "d/$f" "old.${f##*.}" || ok=1; done
      fi
      only_files d "${files[@]}" || ok=1
      record $ok "$name, $mode $n: exit $status, $(head -c 300 err | tr '\n' '|'), files: $(ls -A d | tr '\n' ' ')"
    done
  done
}

sweep run out.csv out.json -- run bouncing_ball --tspan 0,3 --jspan 0,30 --out d/out.csv --summary d/out.json
sweep ensemble out.0.csv out.1.csv out.json -- run bouncing_ball --x0 1,0 --x0 2,0 --tspan 0,2 --jspan 0,20 \
  --out d/out.csv --summary d/out.json
printf 't,j,x\n0,0,1\n1,0,2\n1,1,3\n2,1,4\n' >in.csv
sweep arc out.csv -- arc resample in.csv --dt 0.01 --out d/out.csv
finish full_disk
