#!/usr/bin/env bash
# Installs what Huddle needs on a Debian 12 machine, and only what is missing.
# Usage: scripts/install-deps.sh [--browser] [--fuzz] [--format] [--slurm]
#   --browser  adds Chromium, Node and the npm test tools (the viewer's and the editor's tests)
#   --fuzz     adds clang 14 and its runtime (the libFuzzer targets)
#   --format   adds clang-format 14 (scripts/format.sh)
#   --slurm    adds Slurm's controller, node daemon and clients, and munge (the one-node cluster
#              of scripts/slurm-cluster.sh that the Slurm test runs an experiment on)
set -euo pipefail

want_browser=0
want_fuzz=0
want_format=0
want_slurm=0
for arg in "$@"; do
  case "$arg" in
    --browser) want_browser=1 ;;
    --fuzz) want_fuzz=1 ;;
    --format) want_format=1 ;;
    --slurm) want_slurm=1 ;;
    *) echo "install-deps.sh: unknown option $arg" >&2; exit 2 ;;
  esac
done

packages=(cmake ninja-build g++ antlr4 libantlr4-runtime-dev libboost-dev nlohmann-json3-dev
          libeigen3-dev libbox2d-dev libssl-dev openssl googletest libgtest-dev libbenchmark-dev
          dpkg-dev file)  # dpkg-shlibdeps and file: the Debian package's dependencies (CPack)
if [ "$want_browser" = 1 ]; then
  packages+=(chromium)
  # Node and npm may come from elsewhere (NodeSource's nodejs bundles npm and conflicts with
  # Debian's npm package): install Debian's only where the commands are missing.
  command -v node >/dev/null || packages+=(nodejs)
  command -v npm >/dev/null || packages+=(npm)
fi
[ "$want_fuzz" = 1 ] && packages+=(clang-14 libclang-rt-14-dev)
[ "$want_format" = 1 ] && packages+=(clang-format-14)
# scripts/slurm-cluster.sh runs these daemons itself, with its own key and configuration.
[ "$want_slurm" = 1 ] && packages+=(slurmctld slurmd slurm-client munge)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ "$want_browser" = 1 ]; then
  # npm ci again whenever the lock file changed since the last install (npm writes its own copy
  # of the lock into node_modules).
  for dir in web/tests editors/tests; do
    (cd "$dir" && [ node_modules/.package-lock.json -nt package-lock.json ] ||
       PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund)
  done
fi
