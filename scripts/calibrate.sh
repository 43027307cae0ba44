#!/usr/bin/env bash
# The main job: `scripts/calibrate.sh studies/sample1.toml [calibrate options]`.
# Installs what is missing, builds as needed, then runs the calibrate CLI.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/setup.sh" >&2
exec "$here/build/apps/calibrate" "$@"
