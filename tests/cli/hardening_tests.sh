#!/usr/bin/env bash
# Hostile-user tests (issue "Nothing lost, nothing crashes"): output folders, failures inside the
# report, temporaries on signals, option values, input size, failed writes, outputs equal to
# inputs, magnitudes, non-UTF-8 file names and messages. Every case checks the exit code, the
# message, and the file system before and after: nothing deleted, nothing left behind.
#
# Usage: hardening_tests.sh BINARY SOURCE_DIR
set -u
source "$(dirname -- "${BASH_SOURCE[0]}")/lib.sh" "$@"

NET=networks/mpc3-paper.json
ABSNET="$SRC/$NET"
# Reports that test the file system, not the paper section: a network the robot cannot enter, whose
# report is quick (the paper network's runs its multibody comparison, minutes under ASan).
REPNET="$SRC/networks/too-big-nps12.json"
# A signature of everything under a folder (names, types, sizes, contents), to compare before/after.
tree_sig() { (cd "$1" && find . -printf '%p %y %s\n' | sort && find . -type f -print0 | sort -z | xargs -0 -r md5sum) 2>/dev/null | md5sum; }
# run_in DIR ARGS...: like run, but in DIR instead of SRC.
run_in() {
  local dir=$1; shift
  (cd "$dir" && exec timeout -k 5 "$LIMIT" "$BIN" "$@") >"$OUT" 2>"$ERR" </dev/null
  RC=$?
}
# same_tree NAME DIR SIG: the folder is unchanged since SIG was taken.
same_tree() {
  if [ "$(tree_sig "$2")" = "$3" ]; then ok "$1"; else fail "$1" "the file system changed: $(cd "$2" && find . | sort | head -20 | tr '\n' ' ')"; fi
}
# no_temps NAME DIR: nothing pipeclimb-temporary is left in DIR (recursively).
no_temps() {
  local left
  left=$(find "$2" -name '*.pipeclimb-tmp.*' -o -name '*.pipeclimb-old.*' 2>/dev/null | head -3)
  if [ -z "$left" ]; then ok "$1"; else fail "$1" "temporaries left: $left"; fi
}

# ---------------------------------------------------------------------------------------------
# 1. --out replaces only what pipeclimb made, or an empty or missing folder.
# ---------------------------------------------------------------------------------------------
d=$(fresh_dir out-foreign)
mkdir "$d/d"; echo x >"$d/d/notes.txt"
sig=$(tree_sig "$d")
run render "$ABSNET" --out "$d/d" --what overview
expect_err out_foreign_file_refused 2 '--out: ".*/d" holds ".*/d/notes\.txt", which pipeclimb did not write .*allowed: a missing or empty folder, or one that pipeclimb wrote; nothing was changed'
same_tree out_foreign_file_untouched "$d" "$sig"

d=$(fresh_dir out-ancestor)
mkdir -p "$d/proj"; cp "$ABSNET" "$d/proj/net.json"
sig=$(tree_sig "$d")
run_in "$d/proj" render net.json --out ../proj --what overview
expect_err out_ancestor_of_input_refused 2 '--out: "\.\./proj" is the current folder or one of its parents'
run_in "$d" render proj/net.json --out proj --what overview
expect_err out_holding_input_refused 2 '--out: "proj" holds the input "proj/net\.json"'
same_tree out_ancestor_untouched "$d" "$sig"

d=$(fresh_dir out-file)
echo keep >"$d/f.txt"
sig=$(tree_sig "$d")
run report "$ABSNET" --out "$d/f.txt"
expect_err out_regular_file_refused 2 '--out: ".*f\.txt" is a file, not a folder'
ln -s "$d" "$d/link"
sig=$(tree_sig "$d")
run report "$ABSNET" --out "$d/link"
expect_err out_symlink_refused 2 '--out: ".*link" is a symbolic link'
run render "$ABSNET" --out / --what overview
expect_err out_root_refused 2 '--out: "/" is the root folder'
run_in "$d" render "$ABSNET" --out . --what overview
expect_err out_dot_refused 2 '--out: "\." is the current folder'
if stderr_matches 'Success'; then fail out_dot_message "says (Success)"; else ok out_dot_message; fi
same_tree out_file_symlink_root_untouched "$d" "$sig"

# A folder pipeclimb made is replaced; an empty --what is refused and leaves it as it was.
d=$(fresh_dir out-prev)
run render "$ABSNET" --out "$d/prev" --what overview
if [ "$RC" -eq 0 ] && [ -f "$d/prev/overview.png" ] && [ -f "$d/prev/.pipeclimb-output" ]; then ok out_marker_written
else fail out_marker_written "$(rc_why 0); $(ls -A "$d/prev" | tr '\n' ' ')"; fi
sig=$(tree_sig "$d")
run render "$ABSNET" --out "$d/prev" --what ""
expect_err render_what_empty_refused 2 '--what: "" names nothing to render'
same_tree render_what_empty_keeps_previous "$d" "$sig"
run render "$ABSNET" --out "$d/prev" --what overview,charts
if [ "$RC" -eq 0 ] && [ -f "$d/prev/charts/margins.png" ]; then ok out_own_folder_replaced; else fail out_own_folder_replaced "$(rc_why 0)"; fi
echo mine >"$d/prev/charts/mine.txt"
sig=$(tree_sig "$d")
run render "$ABSNET" --out "$d/prev" --what overview
expect_err out_own_folder_with_foreign_file_refused 2 'holds ".*prev/charts/mine\.txt", which pipeclimb did not write'
same_tree out_own_folder_with_foreign_file_untouched "$d" "$sig"

# Trailing slashes work and leave no temporaries.
d=$(fresh_dir out-slash)
run report "$REPNET" --out "$d/out/rep/" --frames 2
if [ "$RC" -le 1 ] && [ -f "$d/out/rep/index.html" ]; then ok out_trailing_slash; else fail out_trailing_slash "$(rc_why 0); $(stderr_flat | cut -c1-200)"; fi
no_temps out_trailing_slash_no_temps "$d"

# ---------------------------------------------------------------------------------------------
# 2. A network that cannot be analysed is an error row, never an abort.
# ---------------------------------------------------------------------------------------------
d=$(fresh_dir report-rows)
python3 - "$d/short.json" <<'PY'
import json, sys
json.dump({"format": "pipeclimb-network/1", "pipe": {"nps": "10", "schedule": "40"},
           "start": {"point_mm": [0, 0, 0], "direction": "+z"},
           "route": [{"type": "pipe", "length_mm": 150}]}, open(sys.argv[1], "w"))
PY
run -t 400 report "$d/short.json" "$REPNET" --out "$d/rep" --frames 2
if [ "$RC" -eq 2 ] && grep -q 'too short for the robot' "$d/rep/short/index.html" && [ -f "$d/rep/too-big-nps12/index.html" ] && grep -q INVALID "$d/rep/index.html"; then
  ok report_short_route_error_row
else fail report_short_route_error_row "$(rc_why 2); $(stderr_flat | cut -c1-300)"; fi
printf '{"format": "pipeclimb-robot/1", "geometry": {"robot_length_mm": 5000}}\n' >"$d/long.json"
run report "$ABSNET" --robot "$d/long.json" --out "$d/rep2" --frames 2
if [ "$RC" -eq 2 ] && grep -q 'too short for the robot (5000 mm long)' "$d/rep2/mpc3-paper/index.html"; then ok report_long_robot_error_row
else fail report_long_robot_error_row "$(rc_why 2)"; fi
run report "$REPNET" /dev/zero --out "$d/rep3" --frames 2
if [ "$RC" -eq 2 ] && grep -q 'not a regular file' "$d/rep3/index.html"; then ok report_device_error_row; else fail report_device_error_row "$(rc_why 2)"; fi
no_temps report_rows_no_temps "$d"

# A full disk: exit 3, the temporary folder removed (needs root to mount a small tmpfs).
d=$(fresh_dir full)
if mount -t tmpfs -o size=2m tmpfs "$d" 2>/dev/null; then
  run report "$REPNET" --out "$d/rep" --frames 2
  expect_err report_full_disk 3 'cannot write .*No space left on device' 0
  left=$(ls -A "$d")
  if [ -z "$left" ]; then ok report_full_disk_leaves_nothing; else fail report_full_disk_leaves_nothing "left: $left"; fi
  # A failed write to a regular-file stdout: exit 3 and what this run wrote is cut off again.
  run import tests/pcf/tee-reducer.pcf -o "$d/ok.json"
  dd if=/dev/zero of="$d/filler" bs=1k count=4096 2>/dev/null
  (cd "$SRC" && exec "$BIN" paths "$NET" --mu all --json) >"$d/paths.json" 2>"$ERR"; RC=$?
  size=$(stat -c %s "$d/paths.json")
  if [ "$RC" -eq 3 ] && [ "$size" -eq 0 ] && stderr_matches 'cannot write to standard output \(No space left on device\)'; then ok stdout_full_disk_truncated
  else fail stdout_full_disk_truncated "exit $RC, $size bytes left; $(stderr_flat | cut -c1-200)"; fi
  umount "$d"
else
  printf 'skip report_full_disk: cannot mount a tmpfs here\n'
fi

# ---------------------------------------------------------------------------------------------
# 3. Signals: temporaries removed on SIGINT/SIGTERM; a SIGKILL's are removed by the next run.
# ---------------------------------------------------------------------------------------------
d=$(fresh_dir signals)
for sig in INT TERM; do
  (cd "$SRC" && exec "$BIN" report networks/*.json --out "$d/rep$sig" --frames 4) >/dev/null 2>"$d/err$sig" &
  pid=$!
  # Signal it once its temporary folder exists (its handlers are installed by then); a fixed
  # sleep raced the start-up of a loaded sanitizer build.
  for _ in $(seq 1 600); do
    ls -A "$d" | grep -q "^\.rep$sig\.pipeclimb-tmp\." && break
    sleep 0.1
  done
  kill -"$sig" "$pid"
  wait "$pid"; rc=$?
  want=$([ "$sig" = INT ] && echo 130 || echo 143)
  if [ "$rc" -eq "$want" ] && grep -q "interrupted by SIG$sig" "$d/err$sig" && [ ! -e "$d/rep$sig" ]; then ok "signal_$sig"
  else fail "signal_$sig" "exit $rc (want $want); $(tail -1 "$d/err$sig")"; fi
  rm -f "$d/err$sig"
done
no_temps signals_leave_no_temps "$d"
(cd "$SRC" && exec "$BIN" report networks/*.json --out "$d/repK" --frames 4) >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  ls -A "$d" | grep -q '^\.repK\.pipeclimb-tmp\.' && break
  sleep 0.1
done
kill -KILL "$pid"; wait "$pid" 2>/dev/null
if ls -A "$d" | grep -q '^\.repK\.pipeclimb-tmp\.'; then ok sigkill_leaves_a_temporary; else fail sigkill_leaves_a_temporary "nothing to clean: $(ls -A "$d")"; fi
run render "$ABSNET" --out "$d/repK" --what overview
if [ "$RC" -eq 0 ]; then no_temps next_run_removes_stale_temporaries "$d"; else fail next_run_removes_stale_temporaries "$(rc_why 0)"; fi

# ---------------------------------------------------------------------------------------------
# 4. Option values: strict numbers, finite, in range, bounded work.
# ---------------------------------------------------------------------------------------------
d=$(fresh_dir options)
sig=$(tree_sig "$d")
run simulate "$NET" --mu nan
expect_err simulate_mu_nan 2 '--mu: "nan" is not a decimal number \(allowed: \[-360, 360\] deg\)'
run render "$NET" --mu nan --out "$d/r"
expect_err render_mu_nan 2 '--mu: "nan" is not a decimal number'
run envelope "$NET" --step-mm nan
expect_err envelope_step_nan 2 '--step-mm: "nan" is not a decimal number'
run export "$NET" --centerline "$d/c.csv" --tolerance-mm nan
expect_err export_tolerance_nan 2 '--tolerance-mm: "nan" is not a decimal number'
run check "$NET" --sweep nan
expect_err check_sweep_nan 2 '--sweep: "nan" is not a decimal number'
run check "$NET" --sweep -5
expect_err check_sweep_negative 2 '--sweep: -5 is outside the allowed range \[0\.1, 120\] deg'
run -t 10 paths "$NET" --sweep 1e-9
expect_err paths_sweep_tiny 2 '--sweep: 1e-9 is outside the allowed range'
run -t 10 paths "$NET" --sweep 1e-6
expect_err paths_sweep_runaway 2 '--sweep: 1e-6 is outside the allowed range'
run paths "$NET" --mu 0x1e
expect_err paths_mu_hex 2 '--mu: "0x1e" is not an angle'
run paths "$NET" --mu "30 "
expect_err paths_mu_trailing_space 2 '--mu: "30 " is not an angle'
run simulate "$NET" --dt-ms 0x10
expect_err simulate_dt_hex 2 '--dt-ms: "0x10" is not a decimal number'
run render "$NET" --frames 3.5 --out "$d/r"
expect_err render_frames_fraction 2 '--frames: "3\.5" is not a whole number \(allowed: a whole number in \[1, 10000\]\)'
run render "$NET" --video-seconds 0 --out "$d/r"
expect_err render_video_seconds_range 2 '--video-seconds: 0 is outside the allowed range \[1, 600\] s'
run report "$NET" --video-seconds 1e9 --out "$d/r"
expect_err report_video_seconds_range 2 '--video-seconds: 1e9 is outside the allowed range \[1, 600\] s'
run -t 10 render "$NET" --frames 10000 --size 7680x4320 --out "$d/r"
expect_err render_pixels_bounded 2 '--frames: pixels to render .* \(allowed: at most 4000000000;'
run -t 10 simulate "$NET" --dt-ms 0.01
expect_err simulate_steps_bounded 2 '--dt-ms: integrator steps over the .* s time limit: .*allowed: at most 4000000;'
mus=$(python3 -c 'print(",".join(str(i / 10) for i in range(1300)))')
run -t 10 paths "$NET" --mu "$mus"
expect_err paths_orientations_bounded 2 '--mu: more than 1200 orientations'
python3 - "$d/long.json" <<'PY'
import json, sys
json.dump({"format": "pipeclimb-network/1", "pipe": {"nps": "10", "schedule": "40"},
           "start": {"point_mm": [0, 0, 0], "direction": "+x"},
           "route": [{"type": "pipe", "length_mm": 1000000}] * 3}, open(sys.argv[1], "w"))
PY
run -t 10 export "$d/long.json" --centerline "$d/c.csv" --step-mm 0.01
expect_err export_samples_bounded 2 '--step-mm: centreline samples: .*allowed: at most 5000000;'
python3 - "$d/wide.json" <<'PY'
import json, sys
json.dump({"format": "pipeclimb-network/1", "pipe": {"nps": "10", "schedule": "40"},
           "start": {"point_mm": [0, 0, 0], "direction": "+x"},
           "route": [{"type": "bend", "angle_deg": 90, "radius_mm": 1000000, "toward": "+y"}]}, open(sys.argv[1], "w"))
PY
run -t 20 export "$d/wide.json" --mesh "$d/m.ply" --tolerance-mm 0.001
expect_err export_mesh_bounded 2 'wide\.json: the bore mesh at a tessellation tolerance of 0\.001 mm would have about .* triangles \(allowed: at most 40000000;'
run -t 10 check "$d/long.json" --mu all --step-mm 0.05
expect_err check_poses_bounded 2 '--step-mm: poses to solve in .*long\.json .*allowed: at most 50000000;'
rm -f "$d/long.json" "$d/wide.json"
same_tree options_write_nothing "$d" "$sig"

# ---------------------------------------------------------------------------------------------
# 5. Input size: only regular files, with a size limit; never blocking.
# ---------------------------------------------------------------------------------------------
d=$(fresh_dir inputs)
run -t 10 info /dev/zero
expect_err input_device 2 '/dev/zero: is not a regular file \(a FIFO, device or socket\), not a network file'
mkfifo "$d/fifo.json"
run -t 10 info "$d/fifo.json"
expect_err input_fifo_no_hang 2 'fifo\.json: is not a regular file'
run -t 10 paths "$NET" --robot "$d/fifo.json"
expect_err robot_fifo_no_hang 2 'fifo\.json: is not a regular file .*not a robot file'
truncate -s 40M "$d/huge.json"
run -t 10 info "$d/huge.json"
expect_err input_too_large 2 'huge\.json: is 41943040 bytes, more than the 33554432 bytes allowed for a network file'
python3 - "$d/many.json" <<'PY'
import json, sys
json.dump({"format": "pipeclimb-network/1", "pipe": {"nps": "10", "schedule": "40"},
           "start": {"point_mm": [0, 0, 0], "direction": "+x"},
           "route": [{"type": "pipe", "length_mm": 100}] * 100001}, open(sys.argv[1], "w"))
PY
run -t 20 info "$d/many.json"
expect_err input_too_many_fittings 2 'many\.json:[0-9]+:[0-9]+: route: has 100001 fittings \(allowed: at most 100000\)'

# ---------------------------------------------------------------------------------------------
# 6. Failed writes to standard output are exit 3.
# ---------------------------------------------------------------------------------------------
(cd "$SRC" && exec "$BIN" paths "$NET" --json) >/dev/full 2>"$ERR"; RC=$?
expect_err stdout_dev_full_paths 3 'cannot write to standard output'
(cd "$SRC" && exec "$BIN" import tests/pcf/tee-reducer.pcf) >/dev/full 2>"$ERR"; RC=$?
expect_err stdout_dev_full_import 3 'cannot write to standard output'

# ---------------------------------------------------------------------------------------------
# 7. An output path equal to an input, or to another output.
# ---------------------------------------------------------------------------------------------
d=$(fresh_dir same-path)
cp "$SRC/tests/pcf/tee-reducer.pcf" "$d/a.pcf"
cp "$ABSNET" "$d/net.json"
sig=$(tree_sig "$d")
run import "$d/a.pcf" -o "$d/a.pcf"
expect_err import_output_is_input 2 '-o: ".*a\.pcf" is the input ".*a\.pcf"'
run export "$d/net.json" --mesh "$d/x.obj" --centerline "$d/x.obj"
expect_err export_two_outputs_same_path 2 '--centerline: ".*x\.obj" is also the path of --mesh'
run simulate "$d/net.json" --csv "$d/net.json"
expect_err simulate_csv_is_input 2 '--csv: ".*net\.json" is the input'
run_in "$d" import a.pcf -o ./a.pcf
expect_err import_output_is_input_relative 2 '-o: "\./a\.pcf" is the input "a\.pcf"'
same_tree same_path_untouched "$d" "$sig"

# ---------------------------------------------------------------------------------------------
# 8. Magnitudes: physically meaningful bounds; every point of the route; file names are bytes.
# ---------------------------------------------------------------------------------------------
d=$(fresh_dir magnitudes)
for field in 'mass_kg:1e-300' 'suspension.spring_rate_n_per_mm:1e-300' 'traction.creep_speed_mm_s:1e-300' 'inertia.output_inertia_kg_m2:1e-300'; do
  key=${field%%:*}; val=${field#*:}
  python3 - "$d/robot.json" "$key" "$val" <<'PY'
import json, sys
path, key, val = sys.argv[1], sys.argv[2], float(sys.argv[3])
doc = {"format": "pipeclimb-robot/1"}
if "." in key:
    sec, name = key.split(".")
    doc[sec] = {name: val}
else:
    doc[key] = val
json.dump(doc, open(path, "w"))
PY
  run check "$NET" --mu 0 --robot "$d/robot.json"
  expect_err "robot_tiny_${key##*.}" 2 "robot\.json:1:[0-9]+: ${key//./\\.}: 1e-300 is outside the allowed range \["
done
printf '{"format": "pipeclimb-robot/1", "geometry": {"chassis_sides": 3.0000000001}}\n' >"$d/robot.json"
run check "$NET" --mu 0 --robot "$d/robot.json"
expect_err robot_sides_message 2 'geometry\.chassis_sides: 3 is not allowed \(allowed: a whole number from 3 to 64\)'
long=$(python3 -c 'print("1" * 300)')
run export "$NET" --centerline "$d/c.csv" --tolerance-mm "$long"
if [ "$RC" -eq 2 ] && [ "$(stderr_flat | wc -c)" -lt 300 ]; then ok long_number_not_echoed
else fail long_number_not_echoed "exit $RC, $(stderr_flat | wc -c) bytes of message"; fi

# Files named in the corpus: tests/bad/tiny_bend_angle.json, coordinate_beyond_limit.json (run by
# run_cli_tests.sh); here the same through check, to show no command computes with them.
run check tests/bad/tiny_bend_angle.json --mu 0
expect_err check_tiny_bend 2 'tiny_bend_angle\.json:[0-9]+:[0-9]+: route\[1\]\.angle_deg: .* is outside the allowed range \[0\.01, 180\] degrees'
run check tests/bad/coordinate_beyond_limit.json --mu 0
expect_err check_route_leaves_the_box 2 'coordinate_beyond_limit\.json:[0-9]+:[0-9]+: route\[1\]: reaches .* beyond the allowed range \[-1e8, 1e8\] mm'

# A file name that is not UTF-8: JSON escapes it (U+FFFD), the report runs.
name=$(printf 'caf\xe9.json')
cp "$REPNET" "$d/$name"
for cmd in "info" "paths --mu 0" "check --mu 0" "envelope --mu 0" "simulate --mu 0"; do
  run $cmd "$d/$name" --json
  if [ "$RC" -le 1 ] && python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert "caf\ufffd.json" in json.dumps(d, ensure_ascii=False)' "$OUT" 2>/dev/null; then ok "non_utf8_name_${cmd%% *}"
  else fail "non_utf8_name_${cmd%% *}" "$(rc_why 0); $(stderr_flat | cut -c1-200)"; fi
done
run report "$d/$name" --out "$d/rep" --frames 2
if [ "$RC" -le 1 ] && [ -f "$d/rep/index.html" ] && python3 -c 'import sys; open(sys.argv[1], encoding="utf-8").read()' "$d/rep/index.html"; then ok non_utf8_name_report
else fail non_utf8_name_report "$(rc_why 0); $(stderr_flat | cut -c1-200)"; fi

finish
