#!/usr/bin/env bash
# Installs the Debian bookworm packages the testbed needs (only those that are
# missing), then configures and builds it in ${UGV_BUILD_DIR:-build}, and
# installs the npm packages of the Foxglove tests (tests/foxglove/, pinned by
# its package-lock.json) with `npm ci` when they are missing or stale.
# Safe to run again: a second run installs nothing and rebuilds incrementally.
#
#   deploy/setup.sh
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; }
case ${1:-} in
  -h|--help) usage; exit 0 ;;
  ?*) echo "setup.sh: no arguments expected, got '$1'" >&2; usage >&2; exit 2 ;;
esac
build="${UGV_BUILD_DIR:-$repo/build}"

packages=(
  build-essential cmake ccache
  libfastrtps-dev fastddsgen fastdds-tools
  cyclonedds-dev cyclonedds-tools
  libssl-dev openssl
  libeigen3-dev libnlopt-cxx-dev libspdlog-dev libyaml-cpp-dev libcli11-dev
  googletest libgtest-dev libgmock-dev
  python3 python3-matplotlib python3-numpy python3-pil python3-scipy python3-yaml
  python3-dask python3-distributed
  iproute2 nftables iptables libnetfilter-queue-dev
  rt-tests
  nlohmann-json3-dev libwebsocketpp-dev libasio-dev zlib1g-dev libzstd-dev
)
# rt-tests: cyclictest, the host probe beside real-time runs
# (deploy/experiments/host_probe.py).
# Node.js and npm run the official Foxglove clients of the tests; a machine
# with its own Node (>= 18) keeps it.
command -v node > /dev/null && command -v npm > /dev/null || packages+=(nodejs npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# ccache: a second clone or build folder on this machine reuses the compiles
# of the first (paths below the repository are hashed relative to it).
export CCACHE_BASEDIR="$repo"
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache
cmake --build "$build" -j"$(nproc)"

npm_dir="$repo/tests/foxglove"
if [[ ! -f $npm_dir/node_modules/.package-lock.json || $npm_dir/package-lock.json -nt $npm_dir/node_modules/.package-lock.json ]]; then
  echo "setup: npm ci in $npm_dir"
  npm ci --prefix "$npm_dir" --no-audit --no-fund
fi
