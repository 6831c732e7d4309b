#!/usr/bin/env bash
# Sets up a Debian 12 machine for Vantage and builds it. Safe to re-run: packages already
# present are not reinstalled (no apt at all when everything is there), and the build is
# incremental.
#
#   deploy/setup.sh              install what is missing, configure and build into build/
#   deploy/setup.sh --no-build   only install packages (and the tests' npm packages)
#
# The MCAP and live-view tests read Vantage's files with the reference readers, npm packages
# installed into tests/js/node_modules by `npm ci` from the committed lock file
# (docs/view.md): once there, nothing is fetched again until the lock file changes.
#
# Environment: VANTAGE_BUILD_DIR (default build), VANTAGE_WERROR=ON (warnings as errors),
# VANTAGE_SANITIZE=ON (ASan + UBSan), VANTAGE_JOBS (default 2).
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${VANTAGE_BUILD_DIR:-$repo/build}"
jobs="${VANTAGE_JOBS:-2}"

packages=(
  # toolchain (a bare container has none of it); Java runs fastddsgen
  g++ make cmake ninja-build pkg-config default-jre-headless
  # Fast DDS 2.9 and its IDL generator
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # core libraries
  libeigen3-dev libnlopt-cxx-dev libnlopt-dev libyaml-cpp-dev nlohmann-json3-dev
  libcli11-dev libspdlog-dev libfmt-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # tools the test, deploy and bench scripts call (the rest, e.g. awk, sed, timeout, mktemp,
  # is in every Debian install):
  #   jq (records in the integration tests), procps (pgrep, ps), util-linux (setsid,
  #   unshare), iproute2 (ip), python3 (bench/make_tables.py, standard library only),
  #   cyclonedds-tools (idlc: the Idl.CompilesWithIdlc interop test), nftables (nft: packet
  #   loss inside a network namespace), tcpdump (deploy/check-loopback.sh --count-offhost),
  #   openssl (deploy/security/make-certs.sh: DDS Security certificates)
  jq procps util-linux iproute2 python3 cyclonedds-tools nftables tcpdump openssl
  # the Cyclone DDS C robot of the second-vendor test (Ros2.CycloneRobot, docs/ros2.md)
  cyclonedds-dev
  # the live view's WebSocket server (websocketpp on standalone asio)
  libwebsocketpp-dev libasio-dev
  # .ci/format-check (the formatting check of the tree, docs/architecture.md)
  clang-format
)
# node and npm run the reference readers of the tests (tests/js: MCAP and the live view;
# tests/js-ros2: the ROS 2 wire check, Ros2.CdrDecodes). A machine that has them
# from elsewhere (a node package that bundles npm) keeps them: Debian's npm would replace it.
command -v node >/dev/null || packages+=(nodejs)
command -v npm >/dev/null || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#packages[@]} packages present"
fi

# npm ci in $1 (what for: $2) unless its lock file is installed already. Every package is
# checked against the sha512 `integrity` of package-lock.json, so when the registry's TLS
# certificate cannot be verified (a TLS-intercepting proxy whose CA this machine lacks, e.g.
# a fresh container behind one) the fetch is tried once more without TLS verification: a
# changed package still fails its hash.
npm_ci() {
  local dir=$1 what=$2 log
  cmp -s "$dir/package-lock.json" "$dir/node_modules/.vantage-installed-lock.json" && return 0
  echo "setup: npm ci in ${dir#"$repo"/} ($what)"
  log=$(mktemp)
  if ! (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error) >"$log" 2>&1; then
    if grep -qE "SELF_SIGNED_CERT|UNABLE_TO_GET_ISSUER_CERT|UNABLE_TO_VERIFY_LEAF_SIGNATURE|CERT_" "$log"; then
      echo "setup: npm could not verify the registry's TLS certificate; fetching again without TLS" \
        "verification (each package is still checked against its sha512 in package-lock.json)"
      (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error --strict-ssl=false) || { rm -f "$log"; exit 1; }
    else
      cat "$log" >&2; rm -f "$log"; exit 1
    fi
  fi
  rm -f "$log"
  cp "$dir/package-lock.json" "$dir/node_modules/.vantage-installed-lock.json"
}
npm_ci "$repo/tests/js" "the tests' reference readers"
# The ROS 2 wire check's packages (Ros2.CdrDecodes, docs/ros2.md), kept apart from tests/js.
npm_ci "$repo/tests/js-ros2" "the ROS 2 wire check"

[ "${1:-}" = "--no-build" ] && exit 0

generator=()
[ -f "$build_dir/CMakeCache.txt" ] || generator=(-G Ninja)
cmake -S "$repo" -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DVANTAGE_WERROR="${VANTAGE_WERROR:-OFF}" -DVANTAGE_SANITIZE="${VANTAGE_SANITIZE:-OFF}" >/dev/null
cmake --build "$build_dir" -j "$jobs"
echo "setup: built into $build_dir (executables in $build_dir/bin)"
