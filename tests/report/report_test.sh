#!/usr/bin/env bash
# Report tests: escaping of network-supplied strings, every local src/href resolves, an error row
# for an invalid network with exit 2, an interrupted run leaves the previous report intact, and
# the pages load in headless Chromium with no missing resource or script error.
# Usage: report_test.sh BINARY SOURCE_DIR
set -u
BIN=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
TMP=$(mktemp -d "${TMPDIR:-/tmp}/pipeclimb-report-test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
PASS=0; FAIL=0
ok() { PASS=$((PASS + 1)); echo "ok $1"; }
fail() { FAIL=$((FAIL + 1)); echo "FAIL $1: $2"; }
export -n DISPLAY 2>/dev/null; unset DISPLAY

# A network whose name is a script, beside the paper network, the tee network and an invalid file.
# (The paper's page runs three multibody simulations, ~25 s: the test reports it twice only, here
# and in the determinism check; the other networks are small ones.)
python3 - "$SRC/networks/tee-run-cap-nps10.json" "$TMP/evil.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["name"] = "<script>alert(1)</script>"
d["description"] = "A & B <b>bold</b> \"quoted\""
json.dump(d, open(sys.argv[2], "w"))
PY
cd "$SRC"
"$BIN" report networks/mpc3-paper.json networks/tee-run-cap-nps10.json "$TMP/evil.json" tests/bad/nps_11.json --out "$TMP/out/report" --jobs 2 --frames 2 >"$TMP/stdout" 2>"$TMP/stderr"
rc=$?
if [ "$rc" -eq 2 ]; then ok report_invalid_input_exit_2; else fail report_invalid_input_exit_2 "exit $rc"; fi
idx="$TMP/out/report/index.html"
if [ -s "$idx" ] && grep -q 'INVALID' "$idx" && grep -q 'nps_11.json:4:20: pipe.nps' "$idx" && [ -s "$TMP/out/report/nps_11/index.html" ]; then ok report_error_row_and_page
else fail report_error_row_and_page "no error row/page"; fi
if grep -q '&lt;script&gt;alert(1)&lt;/script&gt;' "$idx" && ! grep -q '<script>alert(1)' "$idx" && \
   ! grep -rq --include='*.html' '<script>alert(1)' "$TMP/out/report" && grep -q 'A &amp; B &lt;b&gt;bold&lt;/b&gt;' "$TMP/out/report/evil/index.html"; then ok report_escapes_network_strings
else fail report_escapes_network_strings "unescaped name or description"; fi
if grep -q 'networks/mpc3-paper.json: ' "$TMP/stderr" && grep -q 'done\]' "$TMP/stderr"; then ok report_progress_on_stderr; else fail report_progress_on_stderr "no progress lines"; fi
why=$(python3 - "$TMP/out/report" <<'PY'
import html.parser, os, sys, urllib.parse
root = sys.argv[1]
bad = []
class P(html.parser.HTMLParser):
    def handle_starttag(self, tag, attrs):
        for k, v in attrs:
            if k in ("src", "href") and v and not v.startswith("#"):
                u = urllib.parse.urlparse(v)
                if u.scheme or u.netloc:
                    bad.append("%s: remote %s" % (self.page, v)); continue
                p = os.path.normpath(os.path.join(os.path.dirname(self.page), urllib.parse.unquote(u.path)))
                if not os.path.exists(p): bad.append("%s: missing %s" % (self.page, v))
                if not os.path.abspath(p).startswith(os.path.abspath(root)): bad.append("%s: outside %s" % (self.page, v))
n = 0
for d, _, files in os.walk(root):
    for f in files:
        if f.endswith(".html"):
            p = P(); p.page = os.path.join(d, f); p.feed(open(p.page, encoding="utf-8").read()); n += 1
if n < 4: bad.append("only %d pages" % n)
print("; ".join(bad[:5]))
PY
)
if [ -z "$why" ]; then ok report_local_links_resolve; else fail report_local_links_resolve "$why"; fi

# Interrupted run: the previous report stays as it was.
before=$(cd "$TMP/out" && find report -type f | sort | xargs md5sum | md5sum)
"$BIN" report networks/tee-run-cap-nps10.json networks/plant-riser-nps10.json --out "$TMP/out/report" --jobs 1 >/dev/null 2>&1 &
pid=$!
sleep 3
kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
after=$(cd "$TMP/out" && find report -type f | sort | xargs md5sum | md5sum)
if [ "$before" = "$after" ]; then ok report_interrupted_keeps_previous; else fail report_interrupted_keeps_previous "report changed"; fi

# Deterministic: the same networks in a run with one job and in the first run (two jobs, beside
# other networks) give byte-identical pages, JSON and CSV (the PNG and WebM files come from
# OpenCV/FFmpeg and are not compared).
"$BIN" report networks/mpc3-paper.json networks/tee-run-cap-nps10.json --out "$TMP/det/a" --jobs 1 --frames 2 >/dev/null 2>&1
why=$(n=$(find "$TMP/det/a" -type f \( -name '*.html' -o -name '*.json' -o -name '*.csv' \) | wc -l) && \
  if [ "$n" -lt 6 ]; then echo "only $n files"; fi; \
  for net in mpc3-paper tee-run-cap-nps10; do \
    diff -rq -x '*.png' -x '*.webm' "$TMP/det/a/$net" "$TMP/out/report/$net" | head -3; done)
if [ -z "$why" ]; then ok report_deterministic; else fail report_deterministic "$why"; fi

# Names from input files never make paths outside --out: a file called "..json" whose network is
# named "../../../escaped", beside a symlink planted in the old report.
mkdir -p "$TMP/safe/in" "$TMP/safe/out"
python3 - "$SRC/networks/tee-run-cap-nps10.json" "$TMP/safe/in/..json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["name"] = "../../../escaped"
json.dump(d, open(sys.argv[2], "w"))
PY
"$BIN" report "$TMP/safe/in/..json" --out "$TMP/safe/out/report" --frames 2 >/dev/null 2>&1
sleep 1
printf 'precious\n' >"$TMP/safe/victim.txt"
rm -f "$TMP/safe/out/report/index.html"
ln -s "$TMP/safe/victim.txt" "$TMP/safe/out/report/index.html"
"$BIN" report "$TMP/safe/in/..json" --out "$TMP/safe/out/report" --frames 2 >/dev/null 2>&1
stray=$(cd "$TMP/safe" && find . -newer victim.txt -not -path './out/report*' -not -path './out' -not -path . -not -path ./in | head -3)
if [ "$(cat "$TMP/safe/victim.txt")" = precious ] && [ -f "$TMP/safe/out/report/index.html" ] && [ ! -L "$TMP/safe/out/report/index.html" ] && \
   [ -z "$stray" ] && ! find "$TMP" -name 'escaped*' | grep -q .; then ok report_paths_stay_inside_out
else fail report_paths_stay_inside_out "victim: $(head -c 20 "$TMP/safe/victim.txt"); stray: $stray"; fi

# Headless Chromium: index and a network page, screenshots; every file the browser asked for must
# exist (its verbose log lists each file URL it loads) and no script error may appear.
chrome_check() {  # URL -> prints problems, empty when clean
  local prof="$TMP/chrome-$RANDOM"
  timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update \
    --disable-sync --no-first-run --user-data-dir="$prof" --enable-logging=stderr --v=1 --window-size=1280,2400 \
    --screenshot="$TMP/shot.png" "$1" >"$TMP/chrome.out" 2>"$TMP/chrome.err"
  [ -s "$TMP/shot.png" ] || echo "no screenshot"
  rm -f "$TMP/shot.png"
  grep -E 'Uncaught|CONSOLE.*[Ee]rror' "$TMP/chrome.err" | head -2
  python3 - "$TMP/chrome.err" <<'PY'
import os, re, sys, urllib.parse
seen = set()
for line in open(sys.argv[1], errors="replace"):
    m = re.search(r"FileURLLoader::Start: (file://\S+)", line)
    if m:
        p = urllib.parse.unquote(urllib.parse.urlparse(m.group(1)).path)
        if p not in seen and not os.path.exists(p): print("missing " + p)
        seen.add(p)
if len(seen) < 2: print("the log lists no loaded files (%d)" % len(seen))
PY
}
if command -v chromium >/dev/null 2>&1; then
  # The check itself must catch a missing file and a script error.
  mkdir -p "$TMP/neg"
  echo '<!DOCTYPE html><html><head><link rel="stylesheet" href="style.css"></head><body><img src="missing.png"><script>undefinedFunction();</script></body></html>' >"$TMP/neg/p.html"
  echo 'body{}' >"$TMP/neg/style.css"
  neg=$(chrome_check "file://$TMP/neg/p.html")
  if echo "$neg" | grep -q 'missing.png' && echo "$neg" | grep -q 'Uncaught'; then ok chromium_check_catches_errors
  else fail chromium_check_catches_errors "did not catch: $neg"; fi
  for page in index.html mpc3-paper/index.html; do
    why=$(chrome_check "file://$TMP/out/report/$page")
    if [ -z "$why" ]; then ok "chromium_$page"; else fail "chromium_$page" "$(echo "$why" | head -3 | tr '\n' ' ')"; fi
  done
else
  fail chromium "chromium is not installed (scripts/setup.sh installs it)"
fi
echo "$PASS passed, $FAIL failed"
[ "$FAIL" -eq 0 ]
