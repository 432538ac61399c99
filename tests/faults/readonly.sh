#!/usr/bin/env bash
# Read-only targets: a read-only folder, and a read-only summary beside a
# writable CSV (which used to be replaced before the summary failed, a
# mix). Each command exits 2 with one error line naming the file, before
# the run, and leaves the previous files as they were. As root, permissions
# do not bind: the commands run as nobody (setpriv), else the test is
# skipped (77). Usage: readonly.sh HYBRIDSIM
FAULT_NAME=readonly
source "$(dirname "$0")/fault_lib.sh"
as_user=()
if [[ $(id -u) -eq 0 ]]; then
  command -v setpriv >/dev/null || { echo "root without setpriv: skipped"; exit 77; }
  as_user=(setpriv --reuid=65534 --regid=65534 --clear-groups)
  chown 65534:65534 "$work"
  "${as_user[@]}" test -x "$hybridsim" || { echo "nobody cannot run $hybridsim: skipped"; exit 77; }
fi
as() { "${as_user[@]}" "$@"; }
as mkdir ro rw
printf 't,j,x\n0,0,1\n' | as tee ro/x.csv rw/x.csv in.csv >/dev/null
printf '{"old": true}\n' | as tee ro/x.json rw/x.json >/dev/null
as chmod 555 ro
as chmod 444 rw/x.json

# case NAME FOLDER ARGS...: exit 2, one line naming a file of FOLDER, the
# files of FOLDER unchanged.
case_() {
  local name="$1" dir="$2"
  shift 2
  local before
  before="$(cd "$dir" && md5sum x.csv x.json)"
  as "$hybridsim" "$@" >/dev/null 2>err
  local status=$? ok=0
  [[ $status -eq 2 ]] && one_error_line err "$dir/" || ok=1
  [[ "$(cd "$dir" && md5sum x.csv x.json)" == "$before" ]] && only_files "$dir" x.csv x.json || ok=1
  record $ok "$name: exit $status, $(tr '\n' '|' <err), files: $(ls -A "$dir" | tr '\n' ' ')"
}
case_ "run, read-only folder" ro run bouncing_ball --out ro/x.csv --summary ro/x.json
case_ "run, read-only summary" rw run bouncing_ball --out rw/x.csv --summary rw/x.json
case_ "ensemble, read-only summary" rw run bouncing_ball --x0 1,0 --x0 2,0 --out rw/x.csv --summary rw/x.json
case_ "arc, read-only folder" ro arc select in.csv --components x --out ro/x.csv
finish readonly
