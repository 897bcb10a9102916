#!/usr/bin/env bash
# Design sweeps in pieces: shards (given, from Slurm's array variables, or run by GNU parallel)
# merged equal the run in one piece byte for byte; a killed shard re-run computes only what it had
# not finished; results of another plan are refused, never overwritten; a merge with variants
# missing says which. Every error: its message and exit 2. `design --out`: its files are the
# command's outputs.
# Usage: design_shards_test.sh BINARY SOURCE_DIR
set -u
source "$(dirname -- "${BASH_SOURCE[0]}")/../cli/lib.sh" "$@"

PLAN=(design networks/mpc3-paper.json networks/too-small-nps8.json --vary stroke_mm=2:20:3
      --vary free_radius_mm=100:150:10)
same_as() { # NAME FILE: the last run's stdout equals FILE
  if [ "$RC" -gt 1 ]; then fail "$1" "$(rc_why 0); $(short "$(stderr_flat)")"
  elif cmp -s "$OUT" "$2"; then ok "$1"
  else fail "$1" "differs from the run in one piece: $(cmp "$OUT" "$2" | head -1)"; fi
}
for enc in json csv text; do
  flag=(); [ "$enc" = text ] || flag=(--$enc)
  run "${PLAN[@]}" "${flag[@]}"
  if [ "$RC" -le 1 ] && [ -s "$OUT" ]; then cp "$OUT" "$TMP/whole.$enc"; ok "whole_$enc"
  else fail "whole_$enc" "$(rc_why 1); $(short "$(stderr_flat)")"; fi
done

# Three shards by --shard, then merged.
for k in 1 2 3; do
  run "${PLAN[@]}" --results "$TMP/r" --shard $k/3
  if [ "$RC" -eq 0 ] && [ ! -s "$OUT" ] && stderr_matches "shard-$k-of-3.jsonl: 14 variants of this shard \(14 computed, 0 already there\)"; then
    ok "shard_$k"
  else fail "shard_$k" "$(rc_why 0); $(short "$(stderr_flat)")"; fi
done
for enc in json csv text; do
  flag=(); [ "$enc" = text ] || flag=(--$enc)
  run design --merge "$TMP/r" "${flag[@]}"
  same_as "merge_equals_whole_$enc" "$TMP/whole.$enc"
done

# The same shards from Slurm's array variables (task ids 4..6, as --array=4-6 gives).
for id in 4 5 6; do
  (cd "$SRC" && SLURM_ARRAY_TASK_ID=$id SLURM_ARRAY_TASK_MIN=4 SLURM_ARRAY_TASK_COUNT=3 \
    timeout 120 "$BIN" "${PLAN[@]}" --results "$TMP/slurm" >/dev/null 2>"$TMP/slurm.err")
done
if [ -f "$TMP/slurm/shard-1-of-3.jsonl" ] && [ -f "$TMP/slurm/shard-3-of-3.jsonl" ] &&
  cmp -s <(sort "$TMP/slurm/shard-2-of-3.jsonl") <(sort "$TMP/r/shard-2-of-3.jsonl"); then
  ok slurm_variables_shard  # the same lines (in the order the variants finished)
else fail slurm_variables_shard "$(ls "$TMP/slurm" 2>&1 | tr '\n' ' '); $(head -c 300 "$TMP/slurm.err")"; fi
run design --merge "$TMP/slurm" --json
same_as merge_of_slurm_shards "$TMP/whole.json"

# GNU parallel on one machine: four shards, two at a time.
if command -v parallel >/dev/null; then
  (cd "$SRC" && timeout 300 parallel -j2 "$BIN" "${PLAN[@]}" --results "$TMP/par" --shard {}/4 \
    ::: 1 2 3 4 >/dev/null 2>"$TMP/par.err")
  run design --merge "$TMP/par" --json
  same_as merge_of_gnu_parallel_shards "$TMP/whole.json"
else
  fail gnu_parallel "GNU parallel is not installed (scripts/setup.sh installs it)"
fi

# A killed shard: kill -9 while it writes, cut its last line short as a kill mid-write would; the
# re-run keeps every finished variant and computes only the rest.
BIG=(design networks/mpc3-paper.json --vary stroke_mm=2:20:1 --vary module_length_mm=100:200:20)
run "${BIG[@]}" --json
cp "$OUT" "$TMP/big.json"
(cd "$SRC" && exec "$BIN" "${BIG[@]}" --results "$TMP/k" --jobs 1 >/dev/null 2>&1) &
pid=$!
f="$TMP/k/shard-1-of-1.jsonl"
for _ in $(seq 1 1200); do
  [ -f "$f" ] && [ "$(wc -l <"$f")" -ge 21 ] && break
  sleep 0.05
done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
done_lines=$(($(wc -l <"$f") - 1))
printf '{"variant":3,"values":[2.5,' >>"$f"
run "${BIG[@]}" --results "$TMP/k" --json
total=114
if [ "$RC" -le 1 ] && [ "$done_lines" -ge 20 ] && [ "$done_lines" -lt $total ] &&
  stderr_matches "114 variants of this shard \($((total - done_lines)) computed, $done_lines already there\)"; then
  ok killed_shard_resumes
else fail killed_shard_resumes "$(rc_why 0); $done_lines done before the kill; $(short "$(stderr_flat)")"; fi
same_as killed_and_resumed_equals_whole "$TMP/big.json"
n_lines=$(($(wc -l <"$f") - 1)); n_unique=$(tail -n +2 "$f" | python3 -c 'import json,sys; print(len({json.loads(l)["variant"] for l in sys.stdin}))')
if [ "$n_lines" -eq $total ] && [ "$n_unique" -eq $total ]; then ok killed_shard_each_variant_once
else fail killed_shard_each_variant_once "$n_lines lines, $n_unique variants (want $total each)"; fi

# Results of another plan: refused, the file untouched.
cp "$TMP/r/shard-1-of-3.jsonl" "$TMP/before.jsonl"
run design networks/mpc3-paper.json --vary stroke_mm=2:20:4 --results "$TMP/r" --shard 1/3
expect_err other_plan_refused 2 'shard-1-of-3\.jsonl:1:1: plan: these results are of another plan or shard'
if cmp -s "$TMP/before.jsonl" "$TMP/r/shard-1-of-3.jsonl"; then ok other_plan_file_untouched
else fail other_plan_file_untouched "the results file changed"; fi
# A merge with a shard missing names the variants without results.
mkdir -p "$TMP/part" && cp "$TMP/r/shard-1-of-3.jsonl" "$TMP/r/shard-2-of-3.jsonl" "$TMP/part/"
run design --merge "$TMP/part"
expect_err merge_missing_variants 2 '--merge: 14 of 42 variants have no results yet \(2, 5, 8, 11, 14, 17, 20, 23, 26, 29, \.\.\.\)'
run design --merge "$TMP/empty-nothing-here"
expect_err merge_not_a_folder 2 'is not a folder of design results'
mkdir -p "$TMP/none"
run design --merge "$TMP/none"
expect_err merge_no_results 2 'holds no results \(shard-K-of-N\.jsonl files\)'
printf 'not json\n' >"$TMP/bad.jsonl"; mkdir -p "$TMP/bad" && cp "$TMP/bad.jsonl" "$TMP/bad/shard-1-of-1.jsonl"
run design --merge "$TMP/bad"
expect_err merge_corrupt_line 2 'shard-1-of-1\.jsonl:1:1: header: not a design result'

# Command-line errors: message and exit 2.
run design networks/mpc3-paper.json --vary stroke_mm=2:20:3 --shard 1/3
expect_err shard_needs_results 2 '--shard: needs --results DIR'
run design networks/mpc3-paper.json --vary stroke_mm=2:20:3 --results "$TMP/e" --shard 4/3
expect_err shard_out_of_range 2 '--shard: "4/3" is not a shard \(allowed: K/N with 1 <= K <= N <= 100000'
run design networks/mpc3-paper.json --vary stroke_mm=2:20:3 --results "$TMP/e" --shard 0/3
expect_err shard_zero 2 '--shard: "0/3" is not a shard'
run design networks/mpc3-paper.json
expect_err no_vary 2 '--vary: no field varied'
run design --vary stroke_mm=2:20:3
expect_err no_inputs 2 'design: no network or PCF file given'
run design networks/mpc3-paper.json --vary wheel_mm=2:20:3
expect_err unknown_field 2 '--vary: "wheel_mm" is not a numeric robot field \(allowed: drive\.input_rpm, '
run design networks/mpc3-paper.json --vary stroke_mm=2:2000:3
expect_err field_range 2 '--vary: "stroke_mm=2:2000:3": geometry\.stroke_mm from 2 to 2000 \(allowed: FROM <= TO within \[0\.1, 1000\]'
run design networks/mpc3-paper.json --vary stroke_mm=2:20:0
expect_err zero_step 2 '--vary: "stroke_mm=2:20:0": step 0 \(allowed: a step > 0\)'
run design networks/mpc3-paper.json --vary stroke_mm=2:20:3 --vary geometry.stroke_mm=4:8:1
expect_err field_twice 2 '--vary: geometry\.stroke_mm is varied twice'
run design networks/mpc3-paper.json --vary stroke_mm=0.1:1000:0.0001 --vary free_radius_mm=5:5000:0.5
expect_err too_many_values 2 '--vary: "stroke_mm=0.1:1000:0.0001" has .* values \(allowed: at most 1000000\)'
run design networks/mpc3-paper.json --vary stroke_mm=1:1000:1 --vary free_radius_mm=5:5000:1
expect_err grid_too_big 2 '--vary: the grid has .* variants \(allowed: at most 1000000'
run design --merge "$TMP/r" --vary stroke_mm=2:20:3
expect_err merge_with_plan 2 '--merge: --vary cannot be given with --merge'
run design networks/no-such.json --vary stroke_mm=2:20:3
expect_err missing_input 2 'networks/no-such\.json'
(cd "$SRC" && SLURM_ARRAY_TASK_ID=7 SLURM_ARRAY_TASK_COUNT=3 timeout 60 "$BIN" "${PLAN[@]}" \
  --results "$TMP/e2" >"$OUT" 2>"$ERR"); RC=$?
expect_err slurm_variables_bad 2 'SLURM_ARRAY_TASK_ID: task 7 of 3 \(min unset\) is not a shard'
if [ ! -e "$TMP/e2" ] && [ ! -e "$TMP/e" ]; then ok errors_write_nothing
else fail errors_write_nothing "a refused run left $(ls -d "$TMP"/e* | tr '\n' ' ')"; fi

# design --out: design.json, design.csv and design.txt are the outputs, with the charts and a page.
run "${PLAN[@]}" --out "$TMP/page"
same_as out_prints_text "$TMP/whole.text"
if cmp -s "$TMP/page/design.json" "$TMP/whole.json" && cmp -s "$TMP/page/design.csv" "$TMP/whole.csv" &&
  cmp -s "$TMP/page/design.txt" "$TMP/whole.text"; then ok out_files_are_the_outputs
else fail out_files_are_the_outputs "design.json/csv/txt differ from --json/--csv/text"; fi
if [ -s "$TMP/page/charts/feasible_stroke_mm_free_radius_mm.png" ] &&
  grep -q 'charts/feasible_stroke_mm_free_radius_mm.png' "$TMP/page/index.html" &&
  grep -q 'Variants' "$TMP/page/index.html"; then ok out_page_and_chart
else fail out_page_and_chart "$(ls -R "$TMP/page" | tr '\n' ' ')"; fi
finish
