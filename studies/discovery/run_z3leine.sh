#!/bin/sh
# Discrepancy discovery on the real Z3 Leine salt test with Burgers as the base model
# (docs/discovery.md "The real salt test"). Usage: studies/discovery/run_z3leine.sh BUILD_DIR OUT_DIR
# The recorded result is studies/discovery/z3leine_summary.json (copied from OUT_DIR/summary.json).
set -eu
build=${1:?build directory}
out=${2:?output directory}
here=$(cd "$(dirname "$0")/../.." && pwd)
"$build/apps/discover" --mapping "$here/studies/lab/z3leine.toml" --base burgers --out "$out"
