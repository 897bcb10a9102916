#!/usr/bin/env bash
# Times `check --mu all --step-mm 1` on the paper network on one core (taskset), with the analytic
# wall distances (default) and forced onto the bore mesh (--wall mesh), and prints the ratio.
# Usage: bench/check_paper.sh [BINARY]   (default build/src/cli/pipeclimb)
set -euo pipefail
cd "$(dirname -- "${BASH_SOURCE[0]}")/.."
bin=${1:-build/src/cli/pipeclimb}
net=networks/mpc3-paper.json
run() {
  local start end
  start=$(date +%s.%N)
  taskset -c 0 "$bin" check "$net" --mu all --step-mm 1 "$@" >/dev/null || true
  end=$(date +%s.%N)
  echo "$end - $start" | bc -l
}
best_auto=1e9
for i in 1 2 3; do t=$(run); best_auto=$(echo "if ($t < $best_auto) $t else $best_auto" | bc -l); done
t_mesh=$(run --wall mesh)
printf 'check --mu all --step-mm 1, paper network, one core\n'
printf '  analytic (auto): %.2f s (best of 3)\n' "$best_auto"
printf '  mesh (--wall mesh, 0.2 mm): %.2f s\n' "$t_mesh"
printf '  mesh / analytic: %.1f x\n' "$(echo "$t_mesh / $best_auto" | bc -l)"
