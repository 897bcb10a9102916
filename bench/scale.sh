#!/usr/bin/env bash
# Issue 9's scale targets on a generated 10,000-fitting route (NPS 10 pipes, LR elbows, 3D bends,
# a tee every 25 pipes): `info`, `paths --mu all` (table, and --json) and `check --mu 0`, wall time
# and peak memory (GNU time's maximum resident set). Targets: paths --mu all < 10 s and < 1 GB,
# check --mu 0 < 60 s.
# Usage: bench/scale.sh [BINARY] [FITTINGS]
set -euo pipefail
cd "$(dirname -- "${BASH_SOURCE[0]}")/.."
bin=${1:-build/src/cli/pipeclimb}
n=${2:-10000}
tmp=$(mktemp -d)
trap 'rm -rf -- "$tmp"' EXIT
python3 - "$n" >"$tmp/meander.json" <<'PY'
import json, sys
n = int(sys.argv[1])
route, turns, k, i = [], ["+y", "+x", "-y", "+x"], 0, 0
while len(route) < n:
    route.append({"type": "tee", "branch_toward": "+z"} if i % 25 == 24 else {"type": "pipe", "length_mm": 600 + 10 * (i % 7)})
    if len(route) >= n: break
    if i % 2 == 0: route.append({"type": "elbow", "angle_deg": 90, "toward": turns[k % 4]})
    else: route.append({"type": "bend", "angle_deg": 90, "radius_d": 3, "toward": turns[k % 4]})
    k += 1; i += 1
print(json.dumps({"format": "pipeclimb-network/1", "name": "meander %d" % n,
                  "pipe": {"nps": "10", "schedule": "40"},
                  "start": {"point_mm": [0, 0, 0], "direction": "+x"}, "route": route}))
PY
measure() { # label, command...
  local label=$1; shift
  /usr/bin/time -f "%e %M" -o "$tmp/t" "$@" >/dev/null 2>"$tmp/err" || { rc=$?; [ $rc -le 1 ] || { cat "$tmp/err"; exit 1; }; }
  read -r secs kb < <(tail -1 "$tmp/t")
  printf '%-34s %8.2f s %8.0f MB\n' "$label" "$secs" "$((kb / 1024))"
}
echo "route: $n fittings"
measure "info" "$bin" info "$tmp/meander.json"
measure "paths --mu all" "$bin" paths "$tmp/meander.json" --mu all
measure "paths --mu all --json" "$bin" paths "$tmp/meander.json" --mu all --json
measure "check --mu 0" "$bin" check "$tmp/meander.json" --mu 0
