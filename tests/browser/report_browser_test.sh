#!/usr/bin/env bash
# A report of three networks (one that passes, one that stops at a tee, one that cannot enter),
# opened in Debian's chromium by playwright-core: tests/browser/report_browser_test.mjs.
# Usage: report_browser_test.sh PIPECLIMB SOURCE_DIR
set -euo pipefail
bin=$1; src=$2
d=$(mktemp -d "${TMPDIR:-/tmp}/pipeclimb-browser.XXXXXX")
trap 'rm -rf "$d"' EXIT
(cd "$src" && "$bin" report networks/mpc3-paper.json networks/tee-run-cap-nps10.json \
   networks/too-small-nps8.json --out "$d/rep" --frames 2 >/dev/null 2>"$d/err") || {
  rc=$?; [ "$rc" -eq 1 ] || { echo "FAIL report: exit $rc: $(tail -2 "$d/err")"; exit 1; }; }
node "$src/tests/browser/report_browser_test.mjs" "$d/rep"
