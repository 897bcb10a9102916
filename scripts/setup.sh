#!/usr/bin/env bash
# Installs pipeclimb's Debian 12 packages (only those missing), configures and builds.
# Usage: scripts/setup.sh [BUILD_DIR]   (default: build)
set -euo pipefail
here=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-"$here/build"}

packages=(
  cmake ninja-build g++ pkg-config python3
  libcgal-dev libgmp-dev libmpfr-dev libeigen3-dev
  libopencv-dev libosmesa6-dev
  libcli11-dev catch2 nlohmann-json3-dev libkainjow-mustache-dev fonts-dejavu-core
  libbenchmark-dev libembree-dev chromium clang-format
  libbullet-dev libtinygltf-dev libssl-dev poppler-utils
  slurm-wlm munge parallel
)
missing=()
# Node.js and npm (for web/): Debian's, unless a node with npm is already there.
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The report's 3-D view (three.js, bundled by esbuild at build time) and the tests' browser and
# glTF checks (playwright-core, gltf-validator) come from the npm registry, pinned by
# web/package-lock.json; installed again only when the lock file changed.
if ! cmp -s "$here/web/package-lock.json" "$here/web/node_modules/.pipeclimb-lock"; then
  echo "setup: installing web/ (npm ci)" >&2
  (cd "$here/web" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  cp "$here/web/package-lock.json" "$here/web/node_modules/.pipeclimb-lock"
fi

# PIPECLIMB_BUILD_BENCH=OFF (CI) leaves out the benchmark programs, which only bench/ runs.
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DPIPECLIMB_BUILD_BENCH="${PIPECLIMB_BUILD_BENCH:-ON}" >/dev/null
# CGAL translation units need ~1 GB each: two jobs on this 2-core machine.
cmake --build "$build" -j2
