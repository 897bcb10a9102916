#!/usr/bin/env bash
# Records the machine-readable outputs of every command on every shipped network (and our own PCF
# files) into DIR, so a refactoring can be checked byte for byte: run it before and after, then
# `diff -r BEFORE AFTER` lists every output that changed.
# Usage: scripts/golden.sh DIR [BINARY]
set -uo pipefail
here=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:?usage: scripts/golden.sh DIR [BINARY]}
bin=$(realpath "${2:-$here/build/src/cli/pipeclimb}")
mkdir -p "$out"
out=$(realpath "$out")
cd "$here"
rec() { # NAME ARGS...: stdout into NAME, exit code into NAME.rc
  local name=$1; shift
  "$bin" "$@" >"$out/$name" 2>/dev/null
  echo $? >"$out/$name.rc"
}
for f in networks/*.json tests/networks/*.json tests/pcf/*.pcf; do
  n=$(basename "$f"); n=${n%.*}
  rec "$n.info.json" info "$f" --json
  rec "$n.paths.json" paths "$f" --json
  rec "$n.paths-all.json" paths "$f" --mu all --json
  rec "$n.paths.csv" paths "$f" --csv
  rec "$n.envelope.json" envelope "$f" --json
  rec "$n.envelope.csv" envelope "$f" --mu 0,30,60 --csv
  rec "$n.check.json" check "$f" --json
  rec "$n.check.txt" check "$f" --mu 0,30,60
  rec "$n.simulate.json" simulate "$f" --mu 30 --json
  rec "$n.simulate-compare.json" simulate "$f" --mu 30 --compare --json
  "$bin" simulate "$f" --mu 30 --csv "$out/$n.simulate.csv" >/dev/null 2>&1
  rec "$n.info.txt" info "$f"
  rec "$n.paths.txt" paths "$f"
done
for f in tests/pcf/*.pcf; do
  n=$(basename "$f" .pcf)
  rec "$n.import.json" import "$f"
  rec "$n.import-list.txt" import "$f" --list
done
rec robot-show.json robot show
rec robot-payload.json robot show --robot networks/robots/mpc3-inspection-payload.json
echo "golden: $(ls "$out" | wc -l) files in $out"
