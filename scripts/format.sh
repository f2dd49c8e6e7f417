#!/usr/bin/env bash
# Lays out the C++ sources (every *.cpp and *.h git tracks) by the repository's .clang-format,
# with clang-format 14: other versions lay the same file out differently, so the check pins it
# (scripts/install-deps.sh --format installs it).
#
# Usage: scripts/format.sh [--check]
#   (none)   rewrites the files whose layout differs, in place
#   --check  changes nothing: lists the files whose layout differs and exits 1 if there are any
#            (scripts/test.sh runs this first, unless HUDDLE_FORMAT_CHECK=0)
# Text that clang-format would make worse (help texts pieced together from string macros) sits
# between `// clang-format off` and `// clang-format on`.
set -euo pipefail

check=0
case "${1:-}" in
  "") ;;
  --check) check=1 ;;
  *) echo "usage: scripts/format.sh [--check]" >&2; exit 2 ;;
esac
[ $# -le 1 ] || { echo "usage: scripts/format.sh [--check]" >&2; exit 2; }

cd "$(dirname "$0")/.."
clang_format=clang-format-14
if ! command -v "$clang_format" >/dev/null; then
  echo "format.sh: no $clang_format: run scripts/install-deps.sh --format" >&2
  exit 2
fi

mapfile -d '' files < <(git ls-files -z -- '*.cpp' '*.h')
[ ${#files[@]} -gt 0 ] || { echo "format.sh: no C++ files tracked by git" >&2; exit 2; }

if [ "$check" = 0 ]; then
  "$clang_format" -i --style=file "${files[@]}"
  exit 0
fi

# One process for every file (one per file takes twenty times longer); --dry-run names each
# file that differs in a warning per difference.
if ! report="$("$clang_format" --dry-run --style=file "${files[@]}" 2>&1)"; then
  printf '%s\n' "$report" >&2
  echo "format.sh: $clang_format failed" >&2
  exit 2
fi
mapfile -t differ < <(printf '%s\n' "$report" |
  sed -n 's/^\(.*\):[0-9]*:[0-9]*: warning: code should be clang-formatted.*/\1/p' | sort -u)
if [ ${#differ[@]} -gt 0 ]; then
  echo "format.sh: ${#differ[@]} of ${#files[@]} files differ from .clang-format" \
       "(scripts/format.sh rewrites them; $clang_format FILE | diff FILE - shows how):"
  printf '  %s\n' "${differ[@]}"
  exit 1
fi
echo "format.sh: ${#files[@]} files laid out by .clang-format"
