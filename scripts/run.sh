#!/usr/bin/env bash
# The README's first command: installs what is missing, builds the release preset, and runs the
# main job. Until the server exists the main job is the compiler on the example playbooks: it
# checks every file in plays/ and compiles each to its IR under build/release/ir/.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"

huddle=build/release/huddle
echo "== huddle check plays/*.play"
"$huddle" check plays/*.play
mkdir -p build/release/ir
for play in plays/*.play; do
  out="build/release/ir/$(basename "${play%.play}").ir.json"
  "$huddle" compile "$play" -o "$out"
  echo "compiled $play -> $out"
done
