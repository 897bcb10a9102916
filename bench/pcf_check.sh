#!/usr/bin/env bash
# Times `pipeclimb check FILE.pcf` (PCF import + the default check: every 1° of mu, 5 mm
# stations) on each real plant file in ../shared/data/pcf, best of 3, wall clock, both cores.
# Usage: bench/pcf_check.sh [BINARY]   (default build/src/cli/pipeclimb)
set -euo pipefail
cd "$(dirname -- "${BASH_SOURCE[0]}")/.."
bin=${1:-build/src/cli/pipeclimb}
dir=../shared/data/pcf
[ -d "$dir" ] || { echo "skipped: $dir is absent"; exit 0; }
python3 - "$bin" "$dir" <<'PY'
import os, subprocess, sys, time
bin, d = sys.argv[1], sys.argv[2]
files = sorted(f for f in os.listdir(d) if f.endswith(".pcf"))
print("%-56s %9s %6s %9s" % ("file", "bytes", "lines", "check s"))
for f in files:
    p = os.path.join(d, f)
    best = 1e9
    for _ in range(3):
        t = time.perf_counter()
        r = subprocess.run([bin, "check", p], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        best = min(best, time.perf_counter() - t)
        if r.returncode not in (0, 1):
            sys.exit("%s: exit %d" % (f, r.returncode))
    print("%-56s %9d %6d %9.2f" % (f, os.path.getsize(p), sum(1 for _ in open(p, "rb")), best))
PY
