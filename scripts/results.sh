#!/usr/bin/env bash
# Regenerates docs/results.md: builds the release `huddle`, plays the four experiments of
# experiments/ into results/ (a rerun continues where a run stopped; remove results/ to play them
# afresh), then fills docs/results.md.in's directives with their figures
# (scripts/results_md.py). Nothing in docs/results.md is typed by hand but the template's prose.
#   scripts/results.sh [-j N]       (-j goes to `huddle experiment`; default: every core)
# About 65 minutes on two cores, most of it the adaptation experiment's 14,400 matches.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target huddle
for experiment in ball_advancement role_stability network_sweep adaptation; do
  build/release/huddle experiment "experiments/$experiment.toml" --out "results/$experiment" "$@"
done
scripts/results_md.py docs/results.md.in results > docs/results.md.tmp
mv docs/results.md.tmp docs/results.md
echo "scripts/results.sh: wrote docs/results.md"
