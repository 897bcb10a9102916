#!/usr/bin/env bash
# The README's screenshots (docs/img/): a report of every network in networks/, opened in Debian's
# chromium by the browser test, which takes them (index and paper page at 1280 px, both at 400 px,
# the paper page's 3-D view), and the design sweep's chart. Usage: scripts/screenshots.sh [BUILD_DIR]
set -euo pipefail
here=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-"$here/build"}
d=$(mktemp -d "${TMPDIR:-/tmp}/pipeclimb-shots.XXXXXX")
trap 'rm -rf "$d"' EXIT
(cd "$here" && "$build/src/cli/pipeclimb" report networks/*.json --out "$d/rep" >/dev/null 2>&1) || true
node "$here/tests/browser/report_browser_test.mjs" "$d/rep" --screenshots "$here/docs/img"
# The design sweep's feasible-region chart (README, "Design sweeps").
(cd "$here" && "$build/src/cli/pipeclimb" design networks/mpc3-paper.json --vary stroke_mm=2:20:1 \
  --vary module_length_mm=100:200:10 --out "$d/design" >/dev/null 2>&1) || true
cp "$d/design/charts/feasible_stroke_mm_module_length_mm.png" "$here/docs/img/design-feasible.png"
