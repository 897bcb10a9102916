#!/usr/bin/env bash
# report --pdf: one PDF, a cover with the date, the version and the inputs' SHA-256 (checked
# against sha256sum), then the index and a page per network; read back by poppler's pdfinfo and
# pdftotext. Without the programs it needs, --pdf is refused before any work.
# Usage: report_pdf_test.sh BINARY SOURCE_DIR
set -u
source "$(dirname -- "${BASH_SOURCE[0]}")/../cli/lib.sh" "$@"

# Not the paper network: its page runs three multibody simulations, which this test does not need.
NETS=(networks/tee-run-cap-nps10.json networks/too-small-nps8.json)
run -t 300 report "${NETS[@]}" --out "$TMP/rep" --frames 2 --pdf
pdf="$TMP/rep/report.pdf"
if [ "$RC" -gt 1 ] || [ ! -s "$pdf" ]; then fail report_pdf_written "$(rc_why 1); $(stderr_flat | cut -c1-300)"; finish; fi
ok report_pdf_written
pages=$(pdfinfo "$pdf" 2>/dev/null | awk '/^Pages:/ {print $2}')
# The cover, the index, and at least one page per network.
if [ "${pages:-0}" -ge $((2 + ${#NETS[@]})) ]; then ok "report_pdf_pages ($pages)"
else fail report_pdf_pages "pdfinfo says ${pages:-nothing} pages for ${#NETS[@]} networks"; fi
cover=$(pdftotext -f 1 -l 1 "$pdf" - 2>/dev/null | tr '\n' ' ')
version=$("$BIN" --version | grep -oE '[0-9]+\.[0-9]+\.[0-9]+' | head -1)
if echo "$cover" | grep -qE "Printed 20[0-9]{2}-[0-9]{2}-[0-9]{2}T[0-9:]{8}Z by pipeclimb $version"; then ok report_pdf_cover_date_version
else fail report_pdf_cover_date_version "cover: $(echo "$cover" | cut -c1-200)"; fi
all_hashes=1
for n in "${NETS[@]}"; do
  h=$(sha256sum "$SRC/$n" | cut -c1-64)
  # pdftotext may break the 64 hex digits across lines: compare without spaces.
  echo "$cover" | tr -d ' ' | grep -q "$h" || { all_hashes=0; fail report_pdf_cover_hash "no SHA-256 $h of $n on the cover"; }
done
[ "$all_hashes" = 1 ] && ok report_pdf_cover_hashes
text=$(pdftotext "$pdf" - 2>/dev/null)
if echo "$text" | grep -q "Header through tee runs" && echo "$text" | grep -q "Too small"; then ok report_pdf_has_every_network
else fail report_pdf_has_every_network "a network's page is missing from the text"; fi
if [ ! -e "$TMP/rep/.print" ]; then ok report_pdf_no_leftovers; else fail report_pdf_no_leftovers "$TMP/rep/.print is left"; fi
# No chromium: refused before any work, nothing written.
export PIPECLIMB_CHROMIUM=/nonexistent/chromium
run report "${NETS[0]}" --out "$TMP/rep2" --pdf
unset PIPECLIMB_CHROMIUM
expect_err report_pdf_needs_chromium 2 '--pdf: needs chromium .*nothing was written' 0
if [ ! -e "$TMP/rep2" ]; then ok report_pdf_refused_writes_nothing; else fail report_pdf_refused_writes_nothing "$TMP/rep2 exists"; fi
finish
