#!/usr/bin/env bash
# Mutation testing by hand-picked mutants: plausible one-line bugs (a comparison flipped, a bound
# off by one, a condition dropped, a default changed), each of which some test must catch. The
# habit that keeps the suite honest: when you add a policy, add its mutant here.
#
#   scripts/mutants.sh            every mutant in scripts/mutants.txt
#   scripts/mutants.sh 3 7 12     only those (their numbers in the report)
#   scripts/mutants.sh --list     the mutants, without running anything
#
# It copies the working tree (committed or not) to a scratch folder, $HUDDLE_MUTANTS_DIR
# (default build/mutants, kept between runs, so that only the first run builds everything; with
# ccache if installed), builds it with the dev preset, then for each mutant: replaces
# its text in its file (the text must occur exactly once there), builds only the targets the
# mutant names, runs the tests it names (a ctest -R pattern) and puts the file back. A mutant
# is "caught" when a test fails, "SURVIVED" when they all pass, "no build" when it does not
# compile (a bad mutant: fix the list). Exit status 1 if any survived or did not build.
#
# scripts/mutants.txt: one mutant per line, fields separated by " ¦ " (a broken bar, which no
# source uses): file ¦ original text ¦ mutated text ¦ build targets ¦ ctest pattern ¦ what the
# bug is. Lines starting with # are comments. A few minutes per mutant that touches a library
# many tests link; the report gives each one's time.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
list="$root/scripts/mutants.txt"
scratch="${HUDDLE_MUTANTS_DIR:-$root/build/mutants}"
jobs="${HUDDLE_JOBS:-$(nproc)}"

# The mutants, numbered from 1, their fields separated by the ASCII unit separator (cut takes a
# one-byte delimiter).
sep=$'\x1f'
mapfile -t mutants < <(grep -v '^#' "$list" | grep -v '^[[:space:]]*$' | sed "s/ ¦ /$sep/g")
field() { cut -d"$sep" -f"$2" <<<"$1"; }

if [ "${1:-}" = "--list" ]; then
  for i in "${!mutants[@]}"; do
    m="${mutants[$i]}"
    printf '%3d  %s: %s\n' "$((i + 1))" "$(field "$m" 1)" "$(field "$m" 6)"
  done
  exit 0
fi
chosen=("$@")
if [ ${#chosen[@]} -eq 0 ]; then
  for i in "${!mutants[@]}"; do chosen+=("$((i + 1))"); done
fi

# The scratch copy: the tracked files as they are now, and the viewer's installed test tools.
echo "mutants: copying the tree to $scratch"
mkdir -p "$scratch/src"
git ls-files -z | tar --null -T - -cf - | tar -xf - -C "$scratch/src"
if [ -d web/tests/node_modules ] && [ ! -e "$scratch/src/web/tests/node_modules" ]; then
  ln -s "$root/web/tests/node_modules" "$scratch/src/web/tests/node_modules"
fi
cd "$scratch/src"
launcher=()  # chosen at the first configuring only: changing it later would rebuild everything
if [ ! -e build/dev/CMakeCache.txt ] && command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake --preset dev "${launcher[@]}" >/dev/null
echo "mutants: building the unmutated tree"
cmake --build --preset dev -j "$jobs" >/dev/null

# Replaces the one occurrence of $2 in file $1 by $3; fails if it occurs other than once.
mutate() {
  python3 - "$@" <<'EOF'
import sys
path, original, mutated = sys.argv[1:4]
text = open(path, encoding="utf-8").read()
count = text.count(original)
if count != 1:
    sys.exit(f"{path}: the original text occurs {count} times, not once: {original!r}")
open(path, "w", encoding="utf-8").write(text.replace(original, mutated))
EOF
}

survivors=0
for n in "${chosen[@]}"; do
  m="${mutants[$((n - 1))]}"
  file="$(field "$m" 1)" original="$(field "$m" 2)" mutated="$(field "$m" 3)"
  targets="$(field "$m" 4)" pattern="$(field "$m" 5)" why="$(field "$m" 6)"
  start=$SECONDS
  cp "$file" "$file.unmutated"
  if ! mutate "$file" "$original" "$mutated"; then
    result="bad mutant"
  elif ! cmake --build --preset dev -j "$jobs" --target $targets >/dev/null 2>&1; then
    result="no build"
  elif ctest --preset dev -R "$pattern" -j "$jobs" --no-tests=error >"$scratch/mutant-$n.log" 2>&1; then
    result="SURVIVED"
  else
    # ctest lists the failed tests after this line as "<tab>NUMBER - NAME (Failed)".
    failed="$(sed -n '/The following tests FAILED:/{n;p;q}' "$scratch/mutant-$n.log" |
      sed -E 's/^[[:space:]]*[0-9]+ - //; s/ +# GetParam.*$//; s/ \([A-Za-z ]+\)$//')"
    result="caught by ${failed:-a failing test}"
  fi
  mv "$file.unmutated" "$file"
  [ "${result#caught}" = "$result" ] && survivors=$((survivors + 1))
  line="$(printf '%3d  %-28s %s (%s s)\n     %s: %s' "$n" "$(basename "$file")" "$result" \
    "$((SECONDS - start))" "$why" "$original -> $mutated")"
  echo "$line"
done
# The tree as it was, so that the next run's first build has nothing to do but the last file.
cmake --build --preset dev -j "$jobs" >/dev/null 2>&1 || true

echo
echo "mutants: ${#chosen[@]} tried, $((${#chosen[@]} - survivors)) caught, $survivors not"
[ "$survivors" -eq 0 ]
