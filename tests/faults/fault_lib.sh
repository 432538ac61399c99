# Shared by the fault scripts: a work folder, counting, and the checks that
# an output is either the previous complete file or the new complete one.
set -uo pipefail
hybridsim="$(realpath "$1")"
work="$(mktemp -d "$PWD/${FAULT_NAME:-fault}.XXXXXX")"
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
# The shim and a sanitizer build: ASan wants to come first, the shim only
# wraps a few libc calls and does not mind.
export ASAN_OPTIONS="${ASAN_OPTIONS:-}:verify_asan_link_order=0"
tried=0
handled=0
failures=()

# record OK DESCRIPTION: one tried case, handled when OK is 0.
record() {
  tried=$((tried + 1))
  if [[ $1 -eq 0 ]]; then
    handled=$((handled + 1))
  else
    failures+=("$2")
  fi
}

# one_error_line FILE [SUBSTRING]: FILE is exactly one "hybridsim: error:"
# line (mentioning SUBSTRING).
one_error_line() {
  [[ $(wc -l <"$1") -eq 1 ]] || return 1
  grep -q '^hybridsim: error: ' "$1" || return 1
  [[ $# -lt 2 ]] || grep -qF -- "$2" "$1"
}

# only_files DIR NAME...: DIR holds exactly these names (no temporary left).
only_files() {
  local dir="$1"
  shift
  [[ "$(ls -A "$dir" | sort | tr '\n' ' ')" == "$(printf '%s\n' "$@" | sort | tr '\n' ' ')" ]]
}

# finish NAME: the tried/handled line, the failures, and the exit status.
finish() {
  echo "$1: tried $tried, handled $handled"
  if [[ ${#failures[@]} -gt 0 ]]; then
    printf 'FAIL: %s\n' "${failures[@]:0:20}"
    exit 1
  fi
  exit 0
}
