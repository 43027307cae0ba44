#!/usr/bin/env bash
# The whole default test suite: installs missing Debian packages, builds in Release, runs
# ctest without the `slow` label (long studies: `ctest --test-dir build -L slow`).
#
#   scripts/test.sh                      Release build in build/
#   scripts/test.sh --sanitize [REGEX]   AddressSanitizer + UndefinedBehaviorSanitizer build in
#                                        build-sanitize/ (MPI off), the same suite or the tests
#                                        matching REGEX; any finding fails the test
#                                        (docs/robustness.md).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "--sanitize" ]; then
  "$here/scripts/setup.sh" --no-build
  regex="${2:-}"
  # Eigen allocates through its own aligned malloc when __SANITIZE_ADDRESS__ is defined, the
  # uninstrumented Debian libraries (Ceres) through malloc: inline Eigen code shared between
  # the two would then free with the wrong function (ASan "bad-free" inside Ceres' covariance).
  # glibc's malloc on x86-64 is 16-byte aligned, Eigen's default alignment, so tell Eigen so.
  flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  cmake -S "$here" -B "$here/build-sanitize" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCREEPDEM_WITH_MPI=OFF \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" "${launcher[@]}" >/dev/null
  cmake --build "$here/build-sanitize" -j "$(nproc)"
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  export LSAN_OPTIONS="suppressions=$here/scripts/lsan.supp:print_suppressions=0"
  cd "$here/build-sanitize"
  # Sanitized code runs 2-5x slower; the per-test timeout grows accordingly.
  if [ -n "$regex" ]; then
    ctest -LE slow -R "$regex" --output-on-failure -j "$(nproc)" --timeout 3600
  else
    ctest -LE slow --output-on-failure -j "$(nproc)" --timeout 3600
  fi
  exit 0
fi
"$here/scripts/setup.sh"
cd "$here/build"
ctest -LE slow --output-on-failure -j "$(nproc)" --timeout 900
