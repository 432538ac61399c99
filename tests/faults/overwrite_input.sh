#!/usr/bin/env bash
# An output that would overwrite an input of the same run, or another of
# its outputs, is refused before the run: exit 2, one error line, the file
# unchanged. Names are given in different spellings of one file (./x, a
# symbolic link). Usage: overwrite_input.sh HYBRIDSIM PLUGIN.so
plugin="$(realpath "$2")"
FAULT_NAME=overwrite_input
source "$(dirname "$0")/fault_lib.sh"
cp "$plugin" plugin.so
printf 'model = "bouncing_ball"\n[output]\ncsv = "run.toml"\n' >run.toml
printf 'model = "bouncing_ball"\n[output]\ncsv = "out.csv"\nsummary = "./out.csv"\n' >pair.toml
printf 't,j,x\n0,0,1\n1,0,2\n' >in.csv
ln -s in.csv link.csv

# refused NAME FILE SUBSTRING ARGS...: exit 2, one line with SUBSTRING, FILE unchanged.
refused() {
  local name="$1" file="$2" what="$3"
  shift 3
  local before=""
  [[ -e "$file" ]] && before="$(md5sum <"$file")"
  "$hybridsim" "$@" >/dev/null 2>err
  local status=$? ok=0 after=""
  [[ -e "$file" ]] && after="$(md5sum <"$file")"
  [[ $status -eq 2 ]] && one_error_line err "$what" && [[ "$after" == "$before" ]] || ok=1
  record $ok "$name: exit $status, $(tr '\n' '|' <err)"
}
refused "--out and --summary one file" x.csv "each output needs a file of its own" \
  run bouncing_ball --out x.csv --summary ./x.csv
refused "config writes itself" run.toml "is an input of this run" run --config run.toml
refused "config's csv and summary one file" out.csv "each output needs a file of its own" run --config pair.toml
refused "--out is the plugin" plugin.so "library it has loaded" \
  --plugin ./plugin.so run bouncing_ball --out plugin.so
refused "arc --out is its input" in.csv "is an input of this run" arc select in.csv --components x --out in.csv
refused "arc --out is its input, by a link" in.csv "is an input of this run" \
  arc select link.csv --components x --out in.csv
refused "plot --out is its input" in.csv "is an input of this run" plot in.csv --out in.csv
refused "ensemble summary is a CSV" out.1.csv "each output needs a file of its own" \
  run bouncing_ball --x0 1,0 --x0 2,0 --out out.csv --summary out.1.csv
refused "--out ''" "" "--out: an empty file name" run bouncing_ball --out ""
refused "--out --summary" "" "--out needs a file name" run bouncing_ball --out --summary s.json
[[ ! -e ./--summary ]] || record 1 "--out --summary wrote a file named --summary"
finish overwrite_input
