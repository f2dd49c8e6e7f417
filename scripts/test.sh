#!/usr/bin/env bash
# The README's second command: installs what is missing (Chromium and the npm test tools too, for
# the viewer's browser tests), builds the dev preset (warnings are errors) and runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh --browser
cmake --preset dev >/dev/null
cmake --build --preset dev -j "$(nproc)"
ctest --preset dev -j "$(nproc)"
