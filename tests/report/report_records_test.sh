#!/usr/bin/env bash
# One computation, one encoding: every data file of a report page is byte for byte the output of
# the command docs/formats.md names for it, on the same network with the same options.
# Usage: report_records_test.sh BINARY SOURCE_DIR
set -u
source "$(dirname -- "${BASH_SOURCE[0]}")/../cli/lib.sh" "$@"

NETS=(networks/mpc3-paper.json networks/tee-run-cap-nps10.json tests/pcf/tee-reducer.pcf)
run report "${NETS[@]}" --out "$TMP/rep" --frames 2 --render-mu 30
if [ "$RC" -gt 1 ]; then fail report_runs "$(rc_why 1); $(stderr_flat | cut -c1-300)"; finish; fi
same() { # NAME FILE ARGS...: the file equals the command's standard output
  local name=$1 file=$2; shift 2
  run "$@"
  if [ "$RC" -gt 1 ]; then fail "$name" "$(rc_why 0) for $*"
  elif [ ! -f "$file" ]; then fail "$name" "$file is missing"
  elif cmp -s "$OUT" "$file"; then ok "$name"
  else fail "$name" "$file differs from \`pipeclimb $*\`: $(cmp "$OUT" "$file" | head -1)"; fi
}
for net in "${NETS[@]}"; do
  slug=$(basename "$net"); slug=${slug%.*}
  d="$TMP/rep/$slug"
  same "$slug/info.json" "$d/info.json" info "$net" --json
  same "$slug/paths.json" "$d/paths.json" paths "$net" --mu all --json
  same "$slug/paths.csv" "$d/paths.csv" paths "$net" --mu all --csv
  same "$slug/check.json" "$d/check.json" check "$net" --json
  same "$slug/simulate.json" "$d/simulate.json" simulate "$net" --mu 30 --compare --json
  same "$slug/envelope.csv" "$d/envelope.csv" envelope "$net" --mu 30 --csv
  same "$slug/robot.json" "$d/robot.json" robot show
  # The envelope charts' further rolls: the recommended one (index.json's) and the one that stops
  # soonest (its shortest reach's), each file = `envelope NET --mu MU --csv` at its roll.
  want=$(python3 -c 'import json,sys
r=[n for n in json.load(open(sys.argv[1]))["networks"] if n["slug"]==sys.argv[2]][0]
mus=[]
if r["recommended_mu_deg"] is not None: mus.append(("recommended", r["recommended_mu_deg"]))
w=r["shortest_reach"]["mu_deg"]
if all(abs(w-m)>1e-9 for _,m in mus): mus.append(("worst", w))
print(" ".join("%s=%g" % (k, m) for k, m in mus if abs(m-30)>1e-9))' "$TMP/rep/index.json" "$slug")
  got=""
  for f in "$d"/envelope_*.csv; do
    [ -f "$f" ] || continue
    k=$(basename "$f" .csv); k=${k#envelope_}; mu=$(sed -n 2p "$f" | cut -d, -f1)
    got="$got $k=$mu"
    same "$slug/envelope_$k.csv" "$f" envelope "$net" --mu "$mu" --csv
    if [ -s "$d/charts/margin_strip_$k.png" ] && [ -s "$d/charts/compression_$k.png" ] &&
      grep -q "charts/margin_strip_$k.png" "$d/index.html"; then ok "$slug/charts_$k"
    else fail "$slug/charts_$k" "no strip or compression chart at the $k roll, or not on the page"; fi
  done
  if [ "$(echo $got | tr ' ' '\n' | sort | tr '\n' ' ')" = "$(echo $want | tr ' ' '\n' | sort | tr '\n' ' ')" ]; then
    ok "$slug/further_rolls"
  else fail "$slug/further_rolls" "the page's further rolls are [$got], index.json says [$want]"; fi
  run simulate "$net" --mu 30 --csv "$TMP/series.csv"
  if [ "$RC" -le 1 ] && cmp -s "$TMP/series.csv" "$d/simulate_3ood.csv"; then ok "$slug/simulate_3ood.csv"
  else fail "$slug/simulate_3ood.csv" "differs from \`pipeclimb simulate $net --mu 30 --csv F\`"; fi
  if [[ $net == *.pcf ]]; then  # a plant: the whole line surveyed
    same "$slug/survey.json" "$d/survey.json" survey "$net" --json
    same "$slug/survey.csv" "$d/survey.csv" survey "$net" --csv
    same "$slug/survey.txt" "$d/survey.txt" survey "$net"
    if [ -s "$d/survey_overview.png" ] && grep -q 'id="survey"' "$d/index.html"; then ok "$slug/survey_section"
    else fail "$slug/survey_section" "no survey_overview.png or no survey section on the page"; fi
  elif [ -e "$d/survey.json" ] || grep -q 'id="survey"' "$d/index.html"; then
    fail "$slug/no_survey" "a network file's page has a survey"
  else ok "$slug/no_survey"; fi
  run export "$net" --mesh "$TMP/bore.glb" --mu 30
  if [ "$RC" -eq 0 ] && cmp -s "$TMP/bore.glb" "$d/bore.glb"; then ok "$slug/bore.glb"
  else fail "$slug/bore.glb" "differs from \`pipeclimb export $net --mesh F.glb --mu 30\`"; fi
  run export "$net" --mesh "$TMP/bore.ply"
  if [ "$RC" -eq 0 ] && cmp -s "$TMP/bore.ply" "$d/bore.ply"; then ok "$slug/bore.ply"
  else fail "$slug/bore.ply" "differs from \`pipeclimb export $net --mesh F.ply\`"; fi
done
# Every GLB of the report passes the Khronos validator.
if node "$SRC/tests/scene3d/validate_glb.mjs" "$TMP"/rep/*/bore.glb >"$TMP/validator.txt"; then ok report_glb_valid
else fail report_glb_valid "$(grep -v '^ok' "$TMP/validator.txt" | head -3)"; fi
# index.json and index.csv: one record per network, its numbers those of check.json.
if python3 - "$TMP/rep" <<'PY' >"$TMP/index.txt" 2>&1; then ok index_records; else fail index_records "$(head -3 "$TMP/index.txt")"; fi
import csv, json, sys, pathlib
rep = pathlib.Path(sys.argv[1])
index = json.load(open(rep / "index.json"))
rows = list(csv.DictReader(open(rep / "index.csv", newline="")))
assert index["format"] == "pipeclimb-report-index/1", index["format"]
assert len(index["networks"]) == len(rows) == 3, (len(index["networks"]), len(rows))
for rec, row in zip(index["networks"], rows):
    check = json.load(open(rep / rec["slug"] / "check.json"))
    assert rec["overall"] == check["verdict"] == row["overall"], (rec["slug"], rec["overall"], check["verdict"])
    assert rec["pass_band_deg"] == check["pass_band_deg"], rec["slug"]
    assert rec["recommended_mu_deg"] == check["recommended_mu_deg"], rec["slug"]
    reaches = [(o["reach_mm"], o["mu_deg"]) for o in check["orientations"]]
    shortest = min(reaches)
    assert abs(rec["shortest_reach"]["s_mm"] - shortest[0]) <= 0.005 + 1e-9, (rec["slug"], rec["shortest_reach"], shortest)
    assert abs(float(row["shortest_reach_s_mm"]) - shortest[0]) < 0.01, row
    assert abs(rec["shortest_reach"]["end_s_mm"] - check["traverse"]["end_s_mm"]) <= 0.005 + 1e-9, rec["slug"]
    # The worst margin is one of check's worst places, the smallest over its scale.
    w = rec["worst_margin"]
    if w:
        place = [c for c in check["checks"] if c["name"] == w["check"]]
        assert place and abs(place[0]["margin"] - w["margin"]) <= 5e-5 + 1e-12, (rec["slug"], w, place)
        assert place[0]["where"]["index"] == w["index"], (rec["slug"], w, place)
        assert row["worst_check"] == w["check"] and row["worst_index"] == str(w["index"]), row
print("index: %d records agree with check.json" % len(rows))
PY
# The paper's comparison is chosen by the route, not the file name: a copy under another name.
cp "$SRC/networks/mpc3-paper.json" "$TMP/renamed-copy.json"
run report "$TMP/renamed-copy.json" --out "$TMP/rep2" --frames 2
if grep -q "The paper's numbers beside ours" "$TMP/rep2/renamed-copy/index.html" && \
   ! grep -q "The paper's numbers beside ours" "$TMP/rep/tee-run-cap-nps10/index.html"; then ok paper_section_by_route
else fail paper_section_by_route "the copy has no paper section, or another network has one"; fi
finish
