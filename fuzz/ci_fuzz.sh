#!/usr/bin/env bash
# CI's fuzz stage (.ci/run), also usable by hand: builds the libFuzzer
# targets with clang (CMakePresets.json "fuzz", build/fuzz) and fuzzes each
# for HYBRID_FUZZ_SECONDS (default 120), both at once. Exit status 1 when a
# fuzzer found a crash, a leak, a timeout or an out-of-memory input; every
# input libFuzzer kept is then listed below with its path, its bytes and the
# commands that replay it (docs/user_guide.md, "Developer checks").
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
# clang's runtime libraries (libFuzzer, the sanitizers) are only a
# recommended package of clang-14, which --no-install-recommends leaves out.
HYBRID_DEBIAN_PACKAGES+=(clang libclang-rt-14-dev)
hybrid_ensure_packages

seconds="${HYBRID_FUZZ_SECONDS:-120}"
if ! [[ "$seconds" =~ ^[1-9][0-9]*$ ]]; then
  echo "fuzz/ci_fuzz.sh: HYBRID_FUZZ_SECONDS must be a positive number of seconds, not '$seconds'" >&2
  exit 2
fi
work=build/fuzz/fuzz/work

cmake --preset fuzz -DHYBRID_FUZZ_SECONDS="$seconds"
started=$SECONDS
cmake --build --preset fuzz --parallel "$(nproc)"
echo "fuzz/ci_fuzz.sh: fuzz targets built in $((SECONDS - started)) s"

# Inputs of an earlier run must not be reported as this run's findings.
find "$work" -path '*/artifacts/*' -type f -delete 2>/dev/null || true
status=0
ctest --preset fuzz || status=$?

mapfile -t kept < <(find "$work" -path '*/artifacts/*' -type f | sort)
for f in "${kept[@]}"; do
  harness=$(basename "$(dirname "$(dirname "$f")")")
  echo "fuzz/ci_fuzz.sh: libFuzzer kept $f ($(stat -c %s "$f") bytes):"
  od -A d -c "$f" | head -n 40
  echo "  replay: build/fuzz/fuzz/hybridsim_${harness}_fuzz $f"
  echo "      or: build/release/fuzz/hybridsim_${harness}_replay $f"
  echo "  keep it: cp $f fuzz/regressions/${harness}/<what_it_does>"
done
if [[ $status -ne 0 ]]; then
  echo "fuzz/ci_fuzz.sh: a fuzzer failed (${#kept[@]} input(s) kept under $work)" >&2
  exit 1
fi
echo "fuzz/ci_fuzz.sh: no crash in ${seconds} s per target"
