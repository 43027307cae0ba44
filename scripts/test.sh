#!/usr/bin/env bash
# The whole default test suite: installs missing Debian packages, builds in Release, runs
# ctest without the `slow` label (long studies: `ctest --test-dir build -L slow`).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/setup.sh"
cd "$here/build"
ctest -LE slow --output-on-failure -j "$(nproc)" --timeout 900
