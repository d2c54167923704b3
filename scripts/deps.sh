#!/usr/bin/env bash
# Installs the Debian packages fmp needs, only those that are missing.
# Used by `make demo`, `make test` (via `make deps`) and `.ci/run`.
#
#   scripts/deps.sh            build + test dependencies
#   scripts/deps.sh --bench    also the benchmark peers (OMPL)
#   scripts/deps.sh --check    only report what is missing (exit 1 if anything is)
set -euo pipefail

packages=(
  cmake make g++ pkg-config python3
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev libeigen3-dev
  libprotobuf-dev protobuf-compiler python3-protobuf
  libmimalloc-dev
  capnproto libcapnp-dev
  libssl-dev zlib1g-dev
  googletest libgtest-dev libgmock-dev
  llvm-14-tools clang-format
  snakemake
)
bench_packages=(libbenchmark-dev libompl-dev)

check_only=0
for arg in "$@"; do
  case "$arg" in
    --bench) packages+=("${bench_packages[@]}") ;;
    --check) check_only=1 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "deps.sh: error: unknown option '$arg'" >&2; exit 1 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "deps: missing: ${missing[*]}"
if [ "$check_only" = 1 ]; then exit 1; fi

SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "deps: installed ${#missing[@]} packages"
