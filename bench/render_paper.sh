#!/usr/bin/env bash
# Times `render` on the paper network: 24 frames at 1280x720, the video and all charts, and
# prints pipeclimb's own per-frame figure. Usage: bench/render_paper.sh [BINARY]
set -euo pipefail
cd "$(dirname -- "${BASH_SOURCE[0]}")/.."
bin=${1:-build/src/cli/pipeclimb}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
python3 - "$bin" "$out" <<'PY'
import subprocess, sys, time, os
bin, out = sys.argv[1], sys.argv[2]
env = dict(os.environ); env.pop("DISPLAY", None)
for what in ("frames,video", "overview,frames,video,charts"):
    t = time.perf_counter()
    r = subprocess.run([bin, "render", "networks/mpc3-paper.json", "--mu", "30", "--frames", "24",
                        "--size", "1280x720", "--out", out + "/" + what.replace(",", "_"), "--what", what],
                       env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, check=True)
    line = [l for l in r.stderr.splitlines() if l.startswith("pipeclimb: rendered")]
    print("%-32s %.2f s   %s" % (what, time.perf_counter() - t, line[-1] if line else ""))
PY
