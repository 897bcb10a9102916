#!/usr/bin/env bash
# Times `check --mu all --step-mm 1` on the paper network on one core (taskset), with the analytic
# wall distances (default) and forced onto the bore mesh (--wall mesh), and prints the ratio.
# Usage: bench/check_paper.sh [BINARY]   (default build/src/cli/pipeclimb)
set -euo pipefail
cd "$(dirname -- "${BASH_SOURCE[0]}")/.."
bin=${1:-build/src/cli/pipeclimb}
python3 - "$bin" <<'PY'
import subprocess, sys, time
bin = sys.argv[1]
cmd = ["taskset", "-c", "0", bin, "check", "networks/mpc3-paper.json", "--mu", "all", "--step-mm", "1"]
def run(extra):
    t = time.perf_counter()
    subprocess.run(cmd + extra, stdout=subprocess.DEVNULL, check=False)
    return time.perf_counter() - t
auto = min(run([]) for _ in range(3))
mesh = run(["--wall", "mesh"])
print("check --mu all --step-mm 1, paper network, one core")
print("  analytic (auto): %.2f s (best of 3)" % auto)
print("  mesh (--wall mesh, 0.2 mm): %.2f s" % mesh)
print("  mesh / analytic: %.1f x" % (mesh / auto))
PY
