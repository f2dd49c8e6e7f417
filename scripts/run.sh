#!/usr/bin/env bash
# The README's first command: installs what is missing, builds the release preset, and starts
# the main job: `huddle serve` on the default match (plays/cmpack_legged.play against
# plays/clockwork_orange_2001.play). Open http://127.0.0.1:8080/ to watch; the coach tokens are
# printed at start-up. Extra arguments go to `huddle serve` (see `huddle serve --help`).
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target huddle huddle_man_pages

echo "Starting huddle serve: open the address it prints (http://127.0.0.1:8080/ by default)."
echo "Ctrl-C stops it; the match log stays in logs/."
exec build/release/huddle serve "$@"
