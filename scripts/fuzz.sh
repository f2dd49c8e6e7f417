#!/usr/bin/env bash
# Builds the `fuzz` preset (clang++-14, libFuzzer, ASan, UBSan) and runs the compiler fuzzer for
# a bounded time. SPEC §1.5: the compiler never crashes or hangs, whatever the input.
#
# Usage: scripts/fuzz.sh [SECONDS]        (default 60; HUDDLE_JOBS sets the build jobs, default 2)
#
# Inputs: the seed corpus (plays/*.play and the prelude, copied to build/fuzz/fuzz/seeds at build
# time) and the regression corpus tests/compiler/robustness/crashers/. New interesting inputs go
# to build/fuzz/fuzz/corpus, kept between runs. A crash, leak, UB or an input slower than 10 s is
# written to build/fuzz/fuzz/artifacts/ and the script exits non-zero. To minimise one:
#   build/fuzz/fuzz/compiler_fuzz -minimize_crash=1 -max_total_time=60 \
#       -exact_artifact_path=tests/compiler/robustness/crashers/NAME build/fuzz/fuzz/artifacts/crash-…
# then add it to the regression corpus (the robustness test runs every file there).
set -euo pipefail

seconds="${1:-60}"
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -eq 0 ]; then
  echo "usage: scripts/fuzz.sh [SECONDS]" >&2
  exit 2
fi

cd "$(dirname "$0")/.."
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target compiler_fuzz -j "${HUDDLE_JOBS:-2}"

out=build/fuzz/fuzz
mkdir -p "$out/corpus" "$out/artifacts"
inputs=("$out/corpus" "$out/seeds")
[ -d tests/compiler/robustness/crashers ] && inputs+=(tests/compiler/robustness/crashers)

# -max_len: 64 KiB is several times the largest real playbook and keeps executions fast; the
# robustness test covers the megabyte inputs. -timeout: a 64 KiB input taking 10 s is a hang.
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
exec "$out/compiler_fuzz" \
  -max_total_time="$seconds" \
  -max_len=65536 \
  -timeout=10 \
  -dict=fuzz/playbook.dict \
  -artifact_prefix="$out/artifacts/" \
  -print_final_stats=1 \
  "${inputs[@]}"
