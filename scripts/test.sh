#!/usr/bin/env bash
# The README's second command: installs what is missing (Chromium and the npm test tools too, for
# the viewer's browser tests; clang 14 for the fuzz targets), builds the fuzz preset and runs each
# fuzz target for HUDDLE_FUZZ_SECONDS (default 20; 0 skips the fuzzing: a smoke test that the
# targets build and their corpora still pass; longer runs: scripts/fuzz.sh's header), then builds
# the dev preset (warnings are errors) and runs every test. The suite runs last, so that its
# summary closes the output.
set -euo pipefail
cd "$(dirname "$0")/.."

fuzz_seconds="${HUDDLE_FUZZ_SECONDS:-20}"
if [ "$fuzz_seconds" -gt 0 ]; then
  scripts/install-deps.sh --browser --fuzz
  HUDDLE_JOBS="$(nproc)" scripts/fuzz.sh all "$fuzz_seconds"
else
  scripts/install-deps.sh --browser
fi
cmake --preset dev >/dev/null
cmake --build --preset dev -j "$(nproc)"
ctest --preset dev -j "$(nproc)"
