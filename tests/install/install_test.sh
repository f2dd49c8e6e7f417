#!/usr/bin/env bash
# `cmake --install BUILD --prefix P` as a user runs it: the files land under P, the installed
# huddle serves the viewer and the example playbooks from a folder outside the repository,
# still does after P is moved elsewhere (it finds its files from its own path), and says
# clearly what is wrong with a bad --web-root.
# Usage: install_test.sh BUILD_DIR
set -euo pipefail
build=$1
here=$(cd "$(dirname "$0")" && pwd)
source "$here/serve_from.sh"
unset HUDDLE_WEB_ROOT
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
for f in bin/huddle share/huddle/web/index.html share/huddle/plays/cmpack_legged.play \
         share/huddle/experiments/ball_advancement.toml \
         share/huddle/docs/language.md share/huddle/editors/vscode/package.json \
         share/man/man1/huddle.1 share/man/man1/huddle-serve.1 share/man/man1/huddle-check.1; do
  [ -e "$scratch/prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done
[ ! -e "$scratch/prefix/share/huddle/web/tests" ] || { echo "the viewer's tests were installed"; exit 1; }
grep -q '^\.TH HUDDLE-SERVE 1' "$scratch/prefix/share/man/man1/huddle-serve.1"
grep -q 'max\\-viewers' "$scratch/prefix/share/man/man1/huddle-serve.1" ||
  { echo "huddle-serve.1 lacks the --help text"; exit 1; }
"$scratch/prefix/bin/huddle" --version | grep -Eq '^huddle [0-9]+\.[0-9]+\.[0-9]+$'

mkdir "$scratch/elsewhere"
serve_from "$scratch/elsewhere" "$scratch/prefix/bin/huddle" --half-seconds 5
(cd "$scratch/elsewhere" && "$scratch/prefix/bin/huddle" run --half-seconds 5 >/dev/null)
# The shipped experiments name their playbooks relative to themselves: they read where installed.
(cd "$scratch/elsewhere" &&
  "$scratch/prefix/bin/huddle" experiment "$scratch/prefix/share/huddle/experiments/ball_advancement.toml" --list >/dev/null) ||
  { echo "the installed ball_advancement experiment does not read"; exit 1; }

# Moved: the same tree under another name still finds its share folder.
mv "$scratch/prefix" "$scratch/moved"
serve_from "$scratch/elsewhere" "$scratch/moved/bin/huddle" --half-seconds 5

# A bad --web-root says what is wrong, and exits 2.
mkdir "$scratch/empty"
set +e
missing=$(cd "$scratch/elsewhere" && "$scratch/moved/bin/huddle" serve --port 0 --web-root "$scratch/nowhere" 2>&1)
missing_status=$?
empty=$(cd "$scratch/elsewhere" && "$scratch/moved/bin/huddle" serve --port 0 --web-root "$scratch/empty" 2>&1)
empty_status=$?
set -e
[ "$missing_status" = 2 ] && [[ "$missing" == *"is not a folder"* ]] ||
  { echo "a missing web root: exit $missing_status, $missing"; exit 1; }
[ "$empty_status" = 2 ] && [[ "$empty" == *"has no index.html"* ]] ||
  { echo "a web root without the viewer: exit $empty_status, $empty"; exit 1; }

# Copied without its share folder it says where it looked, and exits 2.
mkdir -p "$scratch/bare/bin"
cp "$scratch/moved/bin/huddle" "$scratch/bare/bin/"
set +e
bare=$(cd "$scratch/elsewhere" && "$scratch/bare/bin/huddle" serve --port 0 2>&1)
bare_status=$?
set -e
[ "$bare_status" = 2 ] && [[ "$bare" == *"cannot find the example playbooks (looked for web/index.html in $scratch/bare/share/huddle)"* ]] ||
  { echo "no share folder: exit $bare_status, $bare"; exit 1; }
echo "install test passed"
