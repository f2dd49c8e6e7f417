#!/usr/bin/env bash
# The Debian package as a user installs it: CPack makes huddle_<version>_<arch>.deb from the
# build, dpkg installs it (its dependencies are Debian's packages of the shared libraries, which
# the build needed too), and the installed /usr/bin/huddle serves the viewer from a folder
# outside the repository. The package is removed again at the end, whatever happened.
# Needs root, or sudo without a password (as scripts/install-deps.sh does).
# Usage: deb_test.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
source "$here/serve_from.sh"
unset HUDDLE_WEB_ROOT

as_root=()
if [ "$(id -u)" != 0 ]; then
  sudo -n true 2>/dev/null || { echo "deb_test: installing a package needs root or sudo without a password"; exit 1; }
  as_root=(sudo -n)
fi
if dpkg-query -W -f='${Status}' huddle 2>/dev/null | grep -q 'install ok installed'; then
  echo "deb_test: a huddle package is installed already; remove it first (dpkg -r huddle)"
  exit 1
fi

scratch=$(mktemp -d)
trap '"${as_root[@]}" dpkg -r huddle >/dev/null 2>&1 || true; rm -rf "$scratch"' EXIT
(cd "$scratch" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$scratch/package" >/dev/null)
deb=$(ls "$scratch"/package/huddle_*_*.deb)
case "$(basename "$deb")" in
  huddle_[0-9]*.[0-9]*.[0-9]*_$(dpkg --print-architecture).deb) ;;
  *) echo "the package is named $(basename "$deb")"; exit 1 ;;
esac
dpkg-deb --field "$deb" Depends | grep -q 'libbox2d' || { echo "the package does not depend on Box2D's"; exit 1; }

"${as_root[@]}" dpkg -i "$deb" >/dev/null
[ -x /usr/bin/huddle ] && [ -f /usr/share/huddle/web/index.html ] && [ -f /usr/share/man/man1/huddle.1 ]
mkdir "$scratch/elsewhere"
serve_from "$scratch/elsewhere" /usr/bin/huddle --half-seconds 5
/usr/bin/huddle check /usr/share/huddle/plays/clockwork_orange_2002.play
echo "package test passed: $(basename "$deb")"
