#!/usr/bin/env bash
# Test names must be stable and readable: GoogleTest prints a parameter it
# cannot name as its bytes ("56-byte object <90-5D ...>"), heap addresses
# included, so the name changes from build to build. Fails listing them.
set -euo pipefail
build="$1"
names=$(ctest --test-dir "$build" -N | sed -n 's/^ *Test *#[0-9]*: //p')
count=$(printf '%s\n' "$names" | grep -c . || true)
if [[ "$count" -lt 10 ]]; then
  echo "ctest -N listed only $count tests in $build: nothing to check" >&2
  exit 1
fi
bad=$(printf '%s\n' "$names" | grep -E 'byte object|<[0-9A-F]{2}-[0-9A-F]{2}' || true)
if [[ -n "$bad" ]]; then
  echo "test names with raw bytes:" >&2
  echo "$bad" >&2
  exit 1
fi
echo "$count test names, all readable"
