#!/usr/bin/env bash
# Sets up and builds (deploy/setup.sh), then runs every test: unit tests of the core and
# integration tests that start the real processes over DDS on localhost, each test on its
# own DDS domain, in parallel. Extra arguments go to ctest (e.g. -L unit, -R Eets).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/deploy/setup.sh"
ctest --test-dir "${VANTAGE_BUILD_DIR:-$repo/build}" -j "${VANTAGE_JOBS:-2}" --output-on-failure "$@"
