#!/usr/bin/env bash
# Bounded resources (issue 17, item 4): inputs that never end or are too
# large, and outputs too large for memory, are refused at once with exit 2
# and one error line naming the problem; a long run without --out keeps
# only what it reports. Each command runs under a virtual-memory cap far
# below what the unbounded reader or grid took (2.9 to 4.2 GB), and under
# `timeout` so that a reader that hangs (a FIFO, /dev/zero) fails the case
# instead of the suite. Usage: bounded_inputs.sh HYBRIDSIM
FAULT_NAME=bounded
source "$(dirname "$0")/fault_lib.sh"
cap_kib=$((1536 * 1024))  # 1.5 GiB of address space: the program and its libraries need ~0.3
# AddressSanitizer reserves terabytes of address space for its shadow
# memory, so an instrumented program cannot start under the cap: there the
# cases check the refusals and the time bound only (the release build,
# where the cap holds, checks the memory).
if (ulimit -v $cap_kib && "$hybridsim" list) >/dev/null 2>&1; then
  cap=(ulimit -v "$cap_kib")
else
  echo "bounded_inputs: $hybridsim does not start under a ${cap_kib} KiB address-space cap (a sanitizer build): no cap"
  cap=(true)
fi
printf 't,j,x\n0,0,1\n1,0,2\n1,1,0\n2,1,1\n' >ok.csv
mkfifo pipe.csv pipe.csv.toml
truncate -s 2G sparse.csv  # 2 GiB of zeros, no block on disk: past the 1 GiB limit
truncate -s 100M zeros.csv # 100 MiB of zeros, within the limit: one line without end
printf 'model = "bouncing_ball"\n' >ok.toml
truncate -s 2G sparse.toml

# refused NAME SUBSTRING ARGS...: exit 2 within the cap and 20 s, one line.
refused() {
  local name="$1" mentions="$2"
  shift 2
  ("${cap[@]}" && timeout 20 "$hybridsim" "$@") >/dev/null 2>err </dev/null
  local status=$?
  [[ $status -eq 2 ]] && one_error_line err "$mentions"
  record $? "$name: exit $status (2 expected), stderr: $(head -c 300 err | tr '\n' '|')"
}
refused "arc stats /dev/zero" "is a character device" arc stats /dev/zero
refused "arc stats FIFO" "is a FIFO" arc stats pipe.csv
refused "arc stats directory" "is a directory" arc stats .
refused "arc stats 2 GiB sparse file" "more than the limit 1073741824" arc stats sparse.csv
refused "arc stats 100 MiB of zeros" "a line longer than 1048576 bytes" arc stats zeros.csv
refused "arc stats row limit" "more than 3 samples" arc stats ok.csv --max-rows 3
refused "arc closeness second a FIFO" "is a FIFO" arc closeness ok.csv pipe.csv
refused "plot /dev/zero" "is a character device" plot /dev/zero --out fig.png
refused "run --config FIFO" "is a FIFO" run --config pipe.csv.toml
refused "run --config 2 GiB sparse file" "more than the limit" run --config sparse.toml
refused "arc resample --dt 1e-9" "more than the memory budget of 4294967296 bytes" arc resample ok.csv --dt 1e-9
refused "run --output-step over budget" "more than the memory budget" \
  run bouncing_ball --tspan 0,10 --output-step 1e-6 --memory-budget 1000000 --out grid.csv
refused "Moreau to 1e9 with --out" "more than the memory budget" \
  run pid-coulomb --solver moreau --tspan 0,1e9 --out moreau.csv

# Raising a limit lets the same file through.
("${cap[@]}" && timeout 20 "$hybridsim" arc stats ok.csv --max-rows 4) >/dev/null 2>err
record $? "arc stats --max-rows 4 on 4 samples: $(tr '\n' '|' <err)"

# Moreau to t = 1e9 without --out: the storage no longer grows with the
# steps (it used to reserve 2.4 GB at once, then grow to 3.5 GB in 20 s).
# Still running after 5 s under the cap means it has not run out of memory.
("${cap[@]}" && timeout 5 "$hybridsim" run pid-coulomb --solver moreau --tspan 0,1e9) >/dev/null 2>err
status=$?
[[ $status -eq 124 ]]
record $? "Moreau to 1e9 without --out: exit $status (124, stopped by timeout, expected), $(head -c 300 err | tr '\n' '|')"

# A FIFO is never opened: its writer is never waited for.
only_files . ok.csv pipe.csv pipe.csv.toml sparse.csv zeros.csv ok.toml sparse.toml err
record $? "files left: $(ls -A | tr '\n' ' ')"
finish bounded_inputs
