#!/usr/bin/env bash
# Builds the `fuzz` preset (clang++-14, libFuzzer, ASan, UBSan) and runs one fuzz target for a
# bounded time. ARCHITECTURE.md's invariants: the compiler never crashes, hangs or throws on user
# input, and no client can take the server down, whatever it sends.
#
# Usage: scripts/fuzz.sh [TARGET] [SECONDS]   (HUDDLE_JOBS sets the build jobs, default 2)
#   TARGET   compiler_fuzz (default)  any bytes as a playbook, through the whole compiler
#            protocol_fuzz            any bytes as a WebSocket text frame: parse_command + answer
#            http_fuzz                any bytes as an HTTP request: Beast's parser + the routes
#            all                      each of them in turn, SECONDS each
#   SECONDS  default 60. CI (scripts/test.sh) runs each target for 60 s (HUDDLE_FUZZ_SECONDS
#            sets another time): a smoke test that the targets build and the corpora still
#            pass, and a minute of search each. Real searching takes longer:
#            an hour per target after a change to the parser, the protocol or the routes
#            (scripts/fuzz.sh protocol_fuzz 3600), overnight before a release. The working corpus
#            is kept between runs, so short runs add up.
#
# Inputs: the seed corpus (compiler: plays/*.play and the prelude, copied to build/fuzz/fuzz/seeds
# at build time; the others: fuzz/seeds/protocol/, fuzz/seeds/http/) and, for the compiler, the
# regression corpus tests/compiler/robustness/crashers/. New interesting inputs go to
# build/fuzz/fuzz/corpus/TARGET, kept between runs. A crash, leak, UB or an input slower than 10 s
# is written to build/fuzz/fuzz/artifacts/TARGET/ and the script exits non-zero. To minimise one:
#   build/fuzz/fuzz/compiler_fuzz -minimize_crash=1 -max_total_time=60 \
#       -exact_artifact_path=tests/compiler/robustness/crashers/NAME \
#       build/fuzz/fuzz/artifacts/compiler_fuzz/crash-…
# then add it to the regression corpus (the robustness test runs every file there); for the
# server's targets, fix the bug with a test in tests/server/ and add the input to its seeds.
set -euo pipefail

usage() {
  echo "usage: scripts/fuzz.sh [compiler_fuzz|protocol_fuzz|http_fuzz|all] [SECONDS]" >&2
  exit 2
}

targets=(compiler_fuzz protocol_fuzz http_fuzz)
target=compiler_fuzz
if [ $# -gt 0 ] && ! [[ "$1" =~ ^[0-9]+$ ]]; then
  target="$1"
  shift
fi
seconds="${1:-60}"
[ $# -le 1 ] || usage
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -eq 0 ]; then usage; fi
if [ "$target" = all ]; then
  run=("${targets[@]}")
else
  [[ " ${targets[*]} " == *" $target "* ]] || usage
  run=("$target")
fi

cd "$(dirname "$0")/.."
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target "${run[@]}" -j "${HUDDLE_JOBS:-2}"

out=build/fuzz/fuzz
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
for t in "${run[@]}"; do
  mkdir -p "$out/corpus/$t" "$out/artifacts/$t"
  inputs=("$out/corpus/$t")
  case "$t" in
    compiler_fuzz)
      inputs+=("$out/seeds")
      [ -d tests/compiler/robustness/crashers ] && inputs+=(tests/compiler/robustness/crashers)
      # -max_len: 64 KiB is several times the largest real playbook and keeps executions fast;
      # the robustness test covers the megabyte inputs.
      options=(-max_len=65536 -dict=fuzz/playbook.dict)
      ;;
    protocol_fuzz)
      inputs+=(fuzz/seeds/protocol)
      # A client frame is at most 64 KiB (protocol::kMaxMessageBytes); most bugs need far less.
      options=(-max_len=65536 -dict=fuzz/protocol.dict)
      ;;
    http_fuzz)
      inputs+=(fuzz/seeds/http)
      # The server's header limit (8 KiB) plus its body limit (8 KiB) and some.
      options=(-max_len=20000 -dict=fuzz/http.dict)
      ;;
  esac
  echo "fuzz.sh: $t for ${seconds} s"
  # -timeout: one input taking 10 s is a hang.
  "$out/$t" \
    -max_total_time="$seconds" \
    -timeout=10 \
    "${options[@]}" \
    -artifact_prefix="$out/artifacts/$t/" \
    -print_final_stats=1 \
    "${inputs[@]}"
done
