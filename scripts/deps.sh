#!/usr/bin/env bash
# Shared set-up for scripts/demo and scripts/test: make sure the Debian 12
# packages libhybrid builds against are present. As root, missing packages are
# installed with apt-get; otherwise the exact apt-get line is printed and the
# script stops, so a user never gets a half-configured build.
set -euo pipefail

HYBRID_DEBIAN_PACKAGES=(
  cmake g++ make
  libeigen3-dev        # Eigen 3.4: fixed-size state vectors
  libsundials-dev      # SUNDIALS 6.4: CVODE with rootfinding
  libboost-dev         # Boost 1.74: odeint (header-only)
  libgtest-dev         # GoogleTest
  libbenchmark-dev     # Google Benchmark
  libcli11-dev         # CLI11: hybridsim command-line parsing
  coinor-csdp          # CSDP: the SDP solver of hybridsim certify
  nlohmann-json3-dev   # nlohmann/json: summary JSON output, run --config FILE.json
  libtomlplusplus-dev  # toml++ 3: run --config FILE.toml
  python3-matplotlib   # hybridsim plot / paper figures
  clang-format         # CTest repo.clang_format: the tree is formatted with .clang-format
)

hybrid_missing_packages() {
  local missing=()
  for p in "${HYBRID_DEBIAN_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  echo "${missing[@]:-}"
}

hybrid_ensure_packages() {
  local missing
  missing="$(hybrid_missing_packages)"
  [[ -z "${missing// /}" ]] && return 0
  if [[ "$(id -u)" -eq 0 ]]; then
    echo "installing missing Debian packages: $missing"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    # shellcheck disable=SC2086
    apt-get install -y -qq --no-install-recommends $missing
  else
    echo "missing Debian packages; run as root:" >&2
    echo "  apt-get install -y $missing" >&2
    exit 1
  fi
}
