#!/usr/bin/env bash
# The tree is formatted with its .clang-format (Debian 12: clang-format 14).
# Fails listing the files that `clang-format -i` would change; exit 77 (a
# skip, with this message) when no clang-format is installed.
set -euo pipefail
root="$1"
tool="${2:-}"
if [[ -z "$tool" || ! -x "$tool" ]]; then
  echo "clang-format not installed (scripts/deps.sh installs it): style not checked" >&2
  exit 77
fi
cd "$root"
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' 2>/dev/null || find . -path ./build -prune -o \( -name '*.cpp' -o -name '*.hpp' \) -print)
if [[ ${#files[@]} -eq 0 ]]; then
  echo "no C++ files found under $root" >&2
  exit 1
fi
bad=()
for f in "${files[@]}"; do
  if ! "$tool" --dry-run --Werror "$f" >/dev/null 2>&1; then bad+=("$f"); fi
done
if [[ ${#bad[@]} -gt 0 ]]; then
  echo "${#bad[@]} of ${#files[@]} files are not formatted (run: $tool -i FILE):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "${#files[@]} files formatted"
