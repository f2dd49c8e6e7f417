#!/usr/bin/env bash
# The README's second command, and what CI runs (.ci/run). It installs what is missing (Chromium
# and the npm test tools too, for the viewer's browser tests; clang 14 for the fuzz targets; Slurm
# and munge, for the tests labelled `slurm` on the one-node cluster of scripts/slurm-cluster.sh,
# which needs root), then:
# 1. checks the C++ layout against .clang-format (scripts/format.sh; HUDDLE_FORMAT_CHECK=0: not);
# 2. builds the fuzz preset and runs each fuzz target for HUDDLE_FUZZ_SECONDS (default 60 each;
#    0 skips the fuzzing; longer runs: scripts/fuzz.sh's header);
# 3. builds the tsan preset's test executables of our own threads and runs the tests labelled
#    `tsan` (the match's agents' thread, the server's I/O lanes: huddle_add_test's TSAN filters in
#    tests/) under ThreadSanitizer; HUDDLE_TSAN=0 skips this;
# 4. builds the dev preset (warnings are errors) and runs every test. The suite runs last, so that
#    its summary closes the output.
set -euo pipefail
cd "$(dirname "$0")/.."

# A golden's update switch makes its test rewrite the golden instead of checking it
# (tests/golden_file.h): a run with one set would pass whatever the code does.
if switches="$(env | grep -o '^UPDATE_[A-Z_]*' | sort | tr '\n' ' ')" && [ -n "$switches" ]; then
  echo "scripts/test.sh: refusing to run with a golden's update switch set: ${switches% }" >&2
  echo "(those re-record the goldens; unset them to test)" >&2
  exit 1
fi

jobs="$(nproc)"
fuzz_seconds="${HUDDLE_FUZZ_SECONDS:-60}"
format_check="${HUDDLE_FORMAT_CHECK:-1}"
tsan="${HUDDLE_TSAN:-1}"

deps=(--browser --slurm)
[ "$fuzz_seconds" -gt 0 ] && deps+=(--fuzz)
[ "$format_check" = 1 ] && deps+=(--format)
scripts/install-deps.sh "${deps[@]}"

if [ "$format_check" = 1 ]; then
  scripts/format.sh --check
fi
if [ "$fuzz_seconds" -gt 0 ]; then
  HUDDLE_JOBS="$jobs" scripts/fuzz.sh all "$fuzz_seconds"
fi
if [ "$tsan" = 1 ]; then
  cmake --preset tsan >/dev/null
  cmake --build --preset tsan -j "$jobs" --target huddle_tsan_tests
  # GCC 12's ThreadSanitizer cannot map its shadow memory on a kernel that randomises more than
  # 28 bits of mmap addresses: there the tests run with address randomisation off.
  no_aslr=()
  if [ "$(cat /proc/sys/vm/mmap_rnd_bits 2>/dev/null || echo 28)" -gt 28 ]; then
    no_aslr=(setarch "$(uname -m)" -R)
  fi
  # --no-tests=error: a filter that no longer names any test fails instead of passing.
  "${no_aslr[@]}" ctest --preset tsan -L tsan -j "$jobs" --no-tests=error
fi
cmake --preset dev >/dev/null
cmake --build --preset dev -j "$jobs"
ctest --preset dev -j "$jobs"
