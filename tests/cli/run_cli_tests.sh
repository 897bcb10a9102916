#!/usr/bin/env bash
# CLI tests for pipeclimb: the bad-input corpus in tests/bad/ (manifest tests/bad/expected.tsv),
# option errors, "nothing is written on exit 2", and a few positive checks.
#
# Usage: run_cli_tests.sh BINARY SOURCE_DIR
#
# Prints one line per case, "ok NAME" or "FAIL NAME: WHY", then "N passed, M failed".
# Exits 0 only if every case passed. Runs from any working directory: the binary is started
# with SOURCE_DIR as its working directory, so network paths in messages are "tests/bad/X.json".
# Temporary files live only under a mktemp -d directory that is removed on exit.
set -u
source "$(dirname -- "${BASH_SOURCE[0]}")/lib.sh" "$@"
MANIFEST="$SRC/tests/bad/expected.tsv"
[ -f "$MANIFEST" ] || { echo "missing manifest $MANIFEST" >&2; exit 2; }

# Snapshot of the working directory the binary runs in, to catch stray (temporary) files there.
snapshot() { (cd "$SRC" && ls -A . tests/bad 2>/dev/null); }
BEFORE=$(snapshot)

# ---------------------------------------------------------------------------------------------
# 1. The bad-input corpus: pipeclimb info tests/bad/FILE, exit code and located message.
# ---------------------------------------------------------------------------------------------
BAD_FILES=()
while IFS=$'\t' read -r file code re rest || [ -n "${file:-}" ]; do
  case "$file" in ''|'#'*) continue ;; esac
  name="bad/${file%.json}"
  if [ -n "${rest:-}" ] || [ -z "${code:-}" ] || [ -z "${re:-}" ]; then
    fail "$name" "malformed manifest row (need file<TAB>exit_code<TAB>regex)"
    continue
  fi
  if [ ! -f "$SRC/tests/bad/$file" ]; then
    fail "$name" "listed in expected.tsv but tests/bad/$file does not exist"
    continue
  fi
  BAD_FILES+=("$file")
  run info "tests/bad/$file"
  expect_err "$name" "$code" "$re"
done <"$MANIFEST"

# Every file in tests/bad/ must be in the manifest.
for f in "$SRC"/tests/bad/*; do
  b=$(basename -- "$f")
  [ "$b" = expected.tsv ] && continue
  if ! cut -f1 "$MANIFEST" | grep -Fxq -- "$b"; then
    fail "manifest/$b" "tests/bad/$b is not listed in expected.tsv"
  fi
done

# ---------------------------------------------------------------------------------------------
# 2. Exit 2 writes nothing: export of every bad network with --mesh and --centerline.
# ---------------------------------------------------------------------------------------------
problems=""
for file in "${BAD_FILES[@]}"; do
  d=$(fresh_dir "export-bad")
  run export "tests/bad/$file" --mesh "$d/OUT.ply" --centerline "$d/OUT2.csv"
  junk=$(dir_junk "$d")
  if [ "$RC" -ne 2 ]; then
    problems+="$file: $(rc_why 2); "
  elif [ -n "$junk" ]; then
    problems+="$file: left [$junk]; "
  elif [ -s "$OUT" ]; then
    problems+="$file: wrote to stdout; "
  fi
done
if [ ${#BAD_FILES[@]} -eq 0 ]; then
  fail export_bad_networks_write_nothing "no bad files to try"
elif [ -z "$problems" ]; then
  ok export_bad_networks_write_nothing
else
  fail export_bad_networks_write_nothing "$(short "$problems")"
fi

# ---------------------------------------------------------------------------------------------
# 3. Option errors (exit 2, nothing written).
# ---------------------------------------------------------------------------------------------
NET=networks/mpc3-paper.json

run info "$NET" --bogus-option
expect_err option_unknown 2 '--bogus-option'

run --bogus-option
expect_err option_unknown_top_level 2 '--bogus-option'

run frobnicate "$NET"
expect_err subcommand_unknown 2 'frobnicate|subcommand'

d=$(fresh_dir "xyz")
run export "$NET" --mesh "$d/OUT.xyz" --centerline "$d/OUT2.csv"
expect_err export_mesh_extension_xyz 2 'OUT\.xyz.*\.ply'
junk=$(dir_junk "$d")
if [ -z "$junk" ]; then ok export_mesh_extension_xyz_writes_nothing
else fail export_mesh_extension_xyz_writes_nothing "exit $RC but left [$junk]"; fi

d=$(fresh_dir "tol")
# The message lists every format, GLB included.
expect_err export_mesh_extension_lists_glb 2 'allowed: \.ply, \.stl, \.off, \.obj, \.glb'
run export "$NET" --mesh "$d/OUT.glb" --mu 400
expect_err export_glb_mu_out_of_range 2 '--mu.*400.*-360, 360'
run export "$NET" --mesh "$d/OUT.glb" --mu nan
expect_err export_glb_mu_nan 2 '--mu: "nan" is not a decimal number'
junk=$(dir_junk "$d")
if [ -z "$junk" ]; then ok export_glb_bad_mu_writes_nothing; else fail export_glb_bad_mu_writes_nothing "left: $junk"; fi
run export "$NET" --mesh "$d/OUT.glb" --mu 0
if [ "$RC" -eq 0 ] && [ "$(head -c 4 "$d/OUT.glb")" = glTF ] && stderr_matches 'wrote .*OUT\.glb: [0-9]+ fittings, [0-9]+ faces.*verdicts at mu 0 deg: (pass|warn|fail)'
then ok export_glb_written; else fail export_glb_written "$(rc_why 0); $(short "$(stderr_flat)")"; fi
rm -f "$d/OUT.glb"
run export "$NET" --mesh "$d/OUT.ply" --centerline "$d/OUT2.csv" --tolerance-mm -1
# The message must name the option, the bad value and the allowed range [0.001, 50].
expect_err export_tolerance_negative 2 '--tolerance-mm.*-1.*0\.001.*50'
junk=$(dir_junk "$d")
if [ -z "$junk" ]; then ok export_tolerance_negative_writes_nothing
else fail export_tolerance_negative_writes_nothing "exit $RC but left [$junk]"; fi

run info "$TMP/no-such-network.json"
expect_err network_file_missing 2 'no-such-network\.json.*(cannot open|[Nn]o such file|does not exist|not found)'

d=$(fresh_dir "missing-export")
run export "$TMP/no-such-network.json" --mesh "$d/OUT.ply" --centerline "$d/OUT2.csv"
expect_err export_network_file_missing 2 'no-such-network\.json'
junk=$(dir_junk "$d")
if [ -z "$junk" ]; then ok export_network_file_missing_writes_nothing
else fail export_network_file_missing_writes_nothing "exit $RC but left [$junk]"; fi

mkdir -p "$TMP/a-directory.json"
run info "$TMP/a-directory.json"
expect_err network_file_is_directory 2 'a-directory\.json.*([Dd]irectory|not a (regular )?file)'

run export "$NET"
expect_err export_nothing_to_export 2 '--mesh'

# One bad file among good ones: exit 2 and no output at all.
run info "$NET" tests/bad/zero_length.json --json
expect_err info_good_and_bad_file 2 'tests/bad/zero_length\.json:8:36'

# An output that cannot be written is exit 3 (SPEC §3), naming the file.
run export "$NET" --mesh "$TMP/no-such-dir/OUT.ply"
expect_err export_unwritable_output 3 'no-such-dir/OUT\.ply' 0

# Robustness: a 100 000-element array (0.6 MB) must be rejected quickly, not in quadratic time.
python3 -c 'import sys; sys.stdout.write("[" + ",".join(["[1]"] * 100000) + "]\n")' >"$TMP/big-array.json"
run -t 10 info "$TMP/big-array.json"
expect_err large_flat_array_rejected_fast 2 'big-array\.json:1:1: .*array'

# ---------------------------------------------------------------------------------------------
# 4. Positive checks.
# ---------------------------------------------------------------------------------------------
run --version
if [ "$RC" -ne 0 ]; then fail version "$(rc_why 0); stderr: $(short "$(stderr_flat)")"
elif ! grep -Eq '[0-9]+\.[0-9]+(\.[0-9]+)?' "$OUT"; then fail version "no version number on stdout: $(short "$(tr '\n' ' ' <"$OUT")")"
else ok version; fi

run --help
if [ "$RC" -ne 0 ]; then fail help "$(rc_why 0); stderr: $(short "$(stderr_flat)")"
elif ! grep -q 'Usage' "$OUT"; then fail help "no usage text on stdout"
else ok help; fi

run info "$NET" --json
if [ "$RC" -ne 0 ]; then
  fail info_json_paper_length "$(rc_why 0); stderr: $(short "$(stderr_flat)")"
else
  why=$(python3 -c '
import json, sys
try:
    d = json.load(open(sys.argv[1]))
except Exception as e:
    print("stdout is not JSON: %s" % e); sys.exit()
if isinstance(d, list):
    d = d[0] if d else {}
v = d.get("centerline_length_mm") if isinstance(d, dict) else None
if not isinstance(v, (int, float)):
    print("no numeric centerline_length_mm: %r" % (v,))
elif abs(v - 3024.49) > 0.05:
    print("centerline_length_mm = %r, expected 3024.49 +- 0.05" % v)
' "$OUT" 2>&1)
  if [ -z "$why" ]; then ok info_json_paper_length; else fail info_json_paper_length "$why"; fi
fi

d=$(fresh_dir "export-ok")
run export "$NET" --mesh "$d/X.ply" --centerline "$d/X.csv"
if [ "$RC" -ne 0 ]; then fail export_paper_ply_csv "$(rc_why 0); stderr: $(short "$(stderr_flat)")"
elif [ ! -s "$d/X.ply" ]; then fail export_paper_ply_csv "X.ply missing or empty"
elif [ ! -s "$d/X.csv" ]; then fail export_paper_ply_csv "X.csv missing or empty"
elif [ "$(dir_junk "$d")" != "X.csv X.ply" ]; then fail export_paper_ply_csv "unexpected files: [$(dir_junk "$d")]"
elif [ "$(head -c 3 "$d/X.ply")" != "ply" ]; then fail export_paper_ply_csv "X.ply does not start with 'ply'"
else ok export_paper_ply_csv; fi

# ---------------------------------------------------------------------------------------------
# 4b. paths and robot files (issue 3).
# ---------------------------------------------------------------------------------------------
run paths "$NET" --robot tests/robots/bad/negative_mass.json
expect_err robot_negative_mass 2 'tests/robots/bad/negative_mass\.json:4:14: mass_kg: -3 .*\[0\.01, 1000\]'
run paths "$NET" --robot tests/robots/bad/unknown_drive_field.json
expect_err robot_unknown_field 2 'unknown_drive_field\.json:3:39: drive\.rpm: unknown field.*input_rpm'
run paths "$NET" --robot tests/robots/bad/roller_outside_module.json
expect_err robot_roller_outside 2 'roller_outside_module\.json:3:[0-9]+: geometry\.roller_offsets_mm\[2\]: 90 mm .*75'
run robot show --robot tests/robots/bad/rpm_is_string.json
expect_err robot_rpm_string 2 'rpm_is_string\.json:3:[0-9]+: drive\.input_rpm: "fast" .*number'
run paths "$NET" --mu 0,abc
expect_err paths_mu_not_a_number 2 '--mu: "abc" is not an angle'
run paths "$NET" --mu 0 --sweep 10
expect_err paths_mu_and_sweep 2 '--sweep'

run paths "$NET" --json
if [ "$RC" -ne 0 ]; then fail paths_json_table_I "$(rc_why 0); stderr: $(short "$(stderr_flat)")"
else
  why=$(python3 -c '
import json, sys, math
d = json.load(open(sys.argv[1]))
want = {0: [0.6706, 1.1647, 1.1647], 30: [0.7148, 1.2852, 1.0000], 60: [0.8353, 1.3294, 0.8353]}
paper = {0: [33.69, 58.51, 58.51], 30: [35.90, 64.57, 50.24], 60: [41.96, 66.78, 41.96]}
errs = []
if abs(d["body_speed_mm_s"] - 50.27) > 0.005: errs.append("body speed %r" % d["body_speed_mm_s"])
if abs(d["traverse_time_s"] - 56.2) > 0.05: errs.append("traverse %r" % d["traverse_time_s"])
for o in d["orientations"]:
    mu = int(o["mu_deg"])
    if [t["id"] for t in o["tracks"]] != ["A", "B", "C"]: errs.append("track order")
    for seg in o["segments"]:
        if seg["index"] not in (1, 3): continue
        for i, t in enumerate(seg["tracks"]):
            if round(t["speed_ratio"], 4) != want[mu][i]: errs.append("mu %d seg %d %s ratio %r" % (mu, seg["index"], t["id"], t["speed_ratio"]))
            ref = paper[mu][i] * math.pi / 3.14
            if abs(t["speed_mm_s"] - ref) / ref > 5e-4: errs.append("mu %d %s speed %r vs %r" % (mu, t["id"], t["speed_mm_s"], ref))
print("; ".join(errs))
' "$OUT" 2>&1)
  if [ -z "$why" ]; then ok paths_json_table_I; else fail paths_json_table_I "$why"; fi
fi
run paths "$NET" --mu all --csv
rows=$(grep -c '^"' "$OUT")
if [ "$RC" -eq 0 ] && [ "$rows" -eq $((120 * 5 * 3)) ]; then ok paths_mu_all_csv_rows; else fail paths_mu_all_csv_rows "rc $RC, $rows rows (want 1800)"; fi
run robot show
if [ "$RC" -eq 0 ] && grep -q '"pipeclimb-robot/1"' "$OUT"; then ok robot_show_default; else fail robot_show_default "rc $RC"; fi

# ---------------------------------------------------------------------------------------------
# 4c. check and envelope (issue 4): verdicts, margins, exit codes.
# ---------------------------------------------------------------------------------------------
run check "$NET" --mu 0,30,60 --step-mm 10
if [ "$RC" -eq 0 ] && grep -Eq 'PASS$' "$OUT" && grep -Eq '^contact +pass' "$OUT" && grep -q '^passes for mu 0, 30, 60 deg' "$OUT"; then ok check_paper_passes; else fail check_paper_passes "rc $RC: $(head -c 300 "$OUT")"; fi
# The plant riser's short-radius elbow leaves under 10 % of the stroke: a warning, which --strict
# makes a failure.
run check networks/plant-riser-nps10.json --mu 0,60 --strict
if [ "$RC" -eq 1 ] && grep -Eq '^stroke +warn' "$OUT"; then ok check_strict_warning_fails; else fail check_strict_warning_fails "$(rc_why 1)"; fi
run check networks/too-big-nps12.json --mu 0 --step-mm 20
if [ "$RC" -eq 1 ] && grep -Eq '^fit +fail +-12\.36 mm' "$OUT" && grep -q 'no wall contact' "$OUT"; then ok check_nps12_fails_fit; else fail check_nps12_fails_fit "rc $RC: $(grep '^fit' "$OUT")"; fi
run check networks/too-small-nps8.json --mu 0 --step-mm 20
if [ "$RC" -eq 1 ] && grep -Eq '^fit +fail +-21\.89 mm' "$OUT" && grep -q 'cannot enter' "$OUT"; then ok check_nps8_fails_fit; else fail check_nps8_fails_fit "rc $RC: $(grep '^fit' "$OUT")"; fi
# Into a tee's branch: the robot stops at the tee (its top module meets the opening) before its
# front reaches the turn; the branch verdict is then not reached. The first failure is named.
run check tests/networks/tee-into-branch.json --mu 0 --step-mm 20
if [ "$RC" -eq 1 ] && grep -Eq '^mu 0 deg stops at s = [0-9.]+ mm \(route\[[01]\] (pipe|tee)\) because contact fails' "$OUT" && grep -Eq '^branch +unreached' "$OUT"; then ok check_tee_branch_fails; else fail check_tee_branch_fails "rc $RC: $(grep -E '^(mu|branch)' "$OUT")"; fi
run check "$NET" --mu 0 --step-mm 20 --json
if [ "$RC" -ne 0 ]; then fail check_json_keys "$(rc_why 0)"
else
  why=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
errs = []
if d.get("verdict") != "pass": errs.append("verdict %r" % d.get("verdict"))
names = [c["name"] for c in d["checks"]]
if names != ["fit", "stroke", "tilt", "contact", "chassis", "traction", "branch"]: errs.append("names %r" % names)
for c in d["checks"]:
    for k in ("name", "status", "margin", "unit", "mu_deg", "module", "where", "message"):
        if k not in c: errs.append("%s lacks %s" % (c.get("name"), k))
    if set(c["where"]) != {"index", "type", "s_mm"}: errs.append("where %r" % c["where"])
print("; ".join(errs))
' "$OUT" 2>&1)
  if [ -z "$why" ]; then ok check_json_keys; else fail check_json_keys "$why"; fi
fi
run check tests/bad/zero_length.json
expect_err check_bad_network 2 'tests/bad/zero_length\.json:8:36'
run check "$NET" --step-mm 0
expect_err check_bad_step 2 '--step-mm'
run check "$NET" --wall exact
expect_err check_bad_wall_mode 2 '--wall'
run envelope "$NET" --mu 30 --step-mm 50 --csv
if [ "$RC" -eq 0 ] && head -1 "$OUT" | grep -q '^mu_deg,s_mm,index,type,module,c_front_mm,c_rear_mm,tilt_deg,contacts' && [ "$(wc -l < "$OUT")" -gt 100 ]; then ok envelope_csv; else fail envelope_csv "rc $RC"; fi
run envelope "$NET" --mu 0 --step-mm 50
if [ "$RC" -eq 0 ] && grep -q '^ *route' "$OUT"; then ok envelope_table; else fail envelope_table "rc $RC"; fi

# ---------------------------------------------------------------------------------------------
# 4d. simulate (issue 5).
# ---------------------------------------------------------------------------------------------
d=$(fresh_dir "simulate")
run simulate "$NET" --mu 30 --json --csv "$d/series.csv"
if [ "$RC" -ne 0 ]; then fail simulate_json_and_csv "$(rc_why 0); stderr: $(short "$(stderr_flat)")"
else
  why=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))["summary"]
errs = []
for k in ("traverse_time_s", "energy", "tracks", "climb_margin"):
    if k not in d: errs.append("no " + k)
for k in ("motor_J", "potential_J", "kinetic_J", "slip_J", "rolling_J", "spring_J", "balance_error"):
    if k not in d["energy"]: errs.append("no energy." + k)
if abs(d["energy"]["balance_error"]) > 0.01: errs.append("balance %r" % d["energy"]["balance_error"])
if [t["id"] for t in d["tracks"]] != ["A", "B", "C"]: errs.append("tracks")
if abs(d["traverse_time_s"] - 56.2) > 0.5: errs.append("time %r" % d["traverse_time_s"])
print("; ".join(errs))
' "$OUT" 2>&1)
  hdr=$(head -1 "$d/series.csv")
  case "$hdr" in t_s,s_mm,v_mm_s,u_A_mm_s,g_A_mm_s,slip_A_mm_s,F_A_n,N_A_n*motor_torque_nm,motor_power_w,motor_rpm,spring_force_n) ;; *) why="$why; csv header: $hdr" ;; esac
  if [ -z "$why" ]; then ok simulate_json_and_csv; else fail simulate_json_and_csv "$why"; fi
fi
run simulate "$NET" --mu 0 --compare
if [ "$RC" -eq 0 ] && grep -q '3ood.*cascade.*locked.*scheduled' "$OUT"; then ok simulate_compare; else fail simulate_compare "rc $RC"; fi
run simulate "$NET" --drive turbo
expect_err simulate_bad_drive 2 '--drive'
run simulate "$NET" --dt-ms 0
expect_err simulate_bad_step 2 '--dt-ms'
run simulate tests/bad/nps_11.json
expect_err simulate_bad_network 2 'tests/bad/nps_11\.json:4:20: pipe\.nps'
# The multibody engine's options (docs/model.md §9).
run simulate "$NET" --engine rigid
expect_err simulate_bad_engine 2 '--engine'
run simulate "$NET" --engine multibody --drive scheduled
expect_err simulate_multibody_scheduled 2 '--drive: scheduled is the reduced model'
run simulate "$NET" --engine multibody --motor dc
expect_err simulate_multibody_dc 2 '--motor: dc is the reduced model'
run simulate "$NET" --compare --compare-engines
expect_err simulate_compare_both 2 '--compare-engines'
run simulate "$NET" --engine multibody --compare
expect_err simulate_multibody_compare 2 '--engine: multibody runs one drive'
run simulate "$NET" --engine multibody --mb-step-ms 0
expect_err simulate_mb_bad_step 2 '--mb-step-ms'
run simulate "$NET" --mb-step-ms 0.5
expect_err simulate_mb_option_unused 2 "--mb-step-ms: is the multibody engine's"
run simulate "$NET" --engine multibody --mb-contact-stiffness nan
expect_err simulate_mb_bad_stiffness 2 '--mb-contact-stiffness'
run simulate "$NET" --engine multibody --mb-mesh-tolerance-mm 5
expect_err simulate_mb_bad_tolerance 2 '--mb-mesh-tolerance-mm'
run simulate "$NET" --engine multibody --mb-lateral-friction maybe
expect_err simulate_mb_bad_lateral 2 '--mb-lateral-friction'
cat > "$TMP/riser.json" <<'JSON'
{"format": "pipeclimb-network/1", "name": "riser", "pipe": {"id_mm": 276.0},
 "start": {"point_mm": [0, 0, 0], "direction": [0, 0, 1]},
 "route": [{"type": "pipe", "length_mm": 400}]}
JSON
run simulate "$TMP/riser.json" --compare-engines --json
if [ "$RC" -eq 0 ] && grep -q '"engine": "multibody"' "$OUT" && grep -q '"engine_name": "Bullet' "$OUT" &&
   grep -q '"engine": "reduced"' "$OUT"; then ok simulate_compare_engines
else fail simulate_compare_engines "rc $RC; $(short "$(head -c 300 "$OUT" | tr '\n' ' ')")"; fi

# ---------------------------------------------------------------------------------------------
# 4e. render (issue 6): files written headless; bad options write nothing.
# ---------------------------------------------------------------------------------------------
d=$(fresh_dir "render")
run render "$NET" --mu 30 --frames 3 --size 320x180 --out "$d/r" --what overview,frames,video
if [ "$RC" -eq 0 ] && [ -s "$d/r/overview.png" ] && [ -s "$d/r/frames/frame_002.png" ] && [ -s "$d/r/traverse.webm" ] && \
   [ "$(head -c 4 "$d/r/traverse.webm" | od -An -tx1 | tr -d ' ')" = "1a45dfa3" ]; then ok render_writes_files
else fail render_writes_files "rc $RC: $(ls -R "$d" | tr '\n' ' ')"; fi
d=$(fresh_dir "render-bad")
run render "$NET" --size 12x12 --out "$d/r"
expect_err render_bad_size 2 '--size: "12x12"'
if [ -e "$d/r" ]; then fail render_bad_size_nothing_written "$d/r exists"; else ok render_bad_size_nothing_written; fi
run render "$NET" --what pictures --out "$d/r"
expect_err render_bad_what 2 '--what: "pictures" is not allowed'

# ---------------------------------------------------------------------------------------------
# 4b. PCF import: the import command, .pcf straight into other commands, option errors.
# ---------------------------------------------------------------------------------------------
PCF=tests/pcf/elbow-planes.pcf
d=$(fresh_dir "import-ok")
run import "$PCF" -o "$d/net.json"
if [ "$RC" -ne 0 ]; then fail import_writes_network "$(rc_why 0); stderr: $(short "$(stderr_flat)")"
elif [ "$(dir_junk "$d")" != "net.json" ]; then fail import_writes_network "unexpected files: [$(dir_junk "$d")]"
elif ! stderr_matches 'route from line 7 to line 78 .* as 15 fittings'; then fail import_writes_network "summary: $(short "$(stderr_flat)")"
else
  cp "$d/net.json" "$TMP/imported.json"
  run info "$TMP/imported.json" --json
  if [ "$RC" -ne 0 ]; then fail import_writes_network "info on the written file: $(rc_why 0)"
  else ok import_writes_network; fi
fi
run import "$PCF"
if [ "$RC" -ne 0 ] || ! head -c 200 "$OUT" | grep -q '"format": "pipeclimb-network/1"'; then
  fail import_to_stdout "$(rc_why 0); stdout: $(short "$(head -c 200 "$OUT" | tr '\n' ' ')")"
else ok import_to_stdout; fi
run import "$PCF" --list
if [ "$RC" -ne 0 ] || ! grep -q '^open ends of pipeline PLANES-1' "$OUT"; then fail import_list "$(rc_why 0)"
else ok import_list; fi
for cmd in info paths check envelope; do
  run "$cmd" "$PCF" --mu 0
  [ "$cmd" = info ] && run info "$PCF"
  if [ "$RC" -ne 0 ]; then fail "pcf_direct_$cmd" "$(rc_why 0); stderr: $(short "$(stderr_flat)")"; else ok "pcf_direct_$cmd"; fi
done
# A command on a PCF says first which route of how many components it analyses, and prints the
# import's warnings (the off-route components among them); a JSON network gets no such note.
run paths tests/pcf/tee-reducer.pcf --mu 0
if [ "$RC" -ne 0 ]; then fail pcf_route_note "$(rc_why 0)"
elif ! head -n 1 "$ERR" | grep -q 'note: tests/pcf/tee-reducer.pcf: one route of the PCF analysed: pipeline "TEE-REDUCER-1", 11 of 13 components (component lines 14 to 60, 6.167 m); 2 components are not on it'; then
  fail pcf_route_note "first stderr line: $(short "$(head -n 1 "$ERR")")"
elif ! stderr_matches 'warning: tests/pcf/tee-reducer.pcf:6:1: PIPE: 2 component\(s\) off the route'; then
  fail pcf_route_note "no off-route warning: $(short "$(stderr_flat)")"
else ok pcf_route_note; fi
run check networks/mpc3-paper.json --mu 0
if stderr_matches 'one route of the PCF'; then fail json_no_route_note "$(short "$(stderr_flat)")"; else ok json_no_route_note; fi
run import "$PCF" -o "$TMP/no-such-dir/net.json"
expect_err import_unwritable_output 3 'no-such-dir/net\.json'
run import tests/pcf/latin1-two-pipelines.pcf --pipeline LINE-C
expect_err import_unknown_pipeline 2 '--pipeline: "LINE-C" is not a PIPELINE-REFERENCE .*"LINE-A", "LINE-B", or all'
run import "$PCF" --start 9999
expect_err import_start_not_an_end 2 '--start: 9999 is not the line of an open end .*allowed: '
run import "$PCF" --start 1,2,x
expect_err import_start_garbage 2 '--start: "1,2,x" is neither a line number nor x,y,z'
run import "$PCF" --branch twelve
expect_err import_branch_garbage 2 '--branch: "twelve" is not LINE or LINE:PORT'
run import tests/pcf/tee-reducer.pcf --branch 25:end9
expect_err import_branch_bad_port 2 '--branch: "25:end9" is not LINE or LINE:PORT'

# survey: its errors, its exit codes (0 every component covered, 1 not), its three records.
run survey networks/mpc3-paper.json
expect_err survey_network_file 2 'mpc3-paper\.json: survey reads PCF files .*check it with `pipeclimb check`'
run survey tests/pcf/plant-two-a.pcf --json --csv
expect_err survey_json_and_csv 2 '--json: --json and --csv cannot both be given'
run survey tests/pcf/no-such.pcf
expect_err survey_missing_file 2 'no-such\.pcf'
run survey tests/pcf/latin1-two-pipelines.pcf --pipeline LINE-C
expect_err survey_unknown_pipeline 2 '--pipeline: "LINE-C" is not a PIPELINE-REFERENCE'
run survey tests/pcf/plant-two-a.pcf --mu 400
expect_err survey_mu_range 2 '--mu'
run survey tests/pcf/plant-two-a.pcf tests/pcf/plant-two-b.pcf --mu 0 --json
if [ "$RC" -ne 0 ]; then fail survey_two_files_json "$(rc_why 0)"
elif ! python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["format"] == "pipeclimb-survey/1", d["format"]
assert d["coverage"]["components_covered"] == d["coverage"]["components_total"] == 8
assert d["coverage"]["length_fraction"] == 1.0
assert [l["line"] for l in d["launch_points"]] == [7, 20]
assert d["routes"][0]["to"] == 2 and d["routes"][0]["retrievable"] is True
assert d["recommended_launch_points"][0]["covered_fraction"] == 1.0
' "$OUT" 2>"$TMP/py.err"; then fail survey_two_files_json "$(head -c 300 "$TMP/py.err")"
else ok survey_two_files_json; fi
run survey tests/pcf/plant-tee-branch-cap.pcf --mu 0 --csv
if [ "$RC" -ne 1 ]; then fail survey_uncovered_exit_1 "$(rc_why 1)"
elif [ "$(head -n 1 "$OUT")" != "file,line,component,length_mm,covered,from,blocked_by" ] || [ "$(grep -c ',0,' "$OUT")" -ne 3 ] || \
     ! grep -q '"tests/pcf/plant-tee-branch-cap.pcf",19,PIPE,2848.00,0,"","on no route from a launch point: reachable only through a branch turn' "$OUT"; then
  fail survey_uncovered_exit_1 "csv: $(short "$(tr '\n' ' ' <"$OUT")")"
else ok survey_uncovered_exit_1; fi
d_s=$(fresh_dir survey-out)
run survey tests/pcf/plant-two-a.pcf --mu 0 --out "$d_s/s"
if [ "$RC" -eq 0 ] && [ -s "$d_s/s/survey.json" ] && [ -s "$d_s/s/survey.csv" ] && cmp -s "$OUT" "$d_s/s/survey.txt"; then ok survey_out_equals_stdout
else fail survey_out_equals_stdout "exit $RC; $(ls -A "$d_s/s" 2>&1 | tr '\n' ' ')"; fi
# --out draws (pipeclimb forwards it to pipeclimb-pictures): the overview is a PNG, and the JSON
# in the folder is the --json output.
if [ "$(head -c 8 "$d_s/s/overview.png" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]; then ok survey_out_overview_png
else fail survey_out_overview_png "no PNG overview.png in $d_s/s: $(ls -A "$d_s/s" 2>&1 | tr '\n' ' ')"; fi
run survey tests/pcf/plant-two-a.pcf --mu 0 --json
if cmp -s "$OUT" "$d_s/s/survey.json"; then ok survey_out_json_equals_stdout
else fail survey_out_json_equals_stdout "survey.json differs from survey --json"; fi
run survey tests/pcf/plant-riser-cap.pcf --open 3
expect_err survey_open_not_a_component 2 '--open: 3 is not the line of a piping component.s record in .*plant-riser-cap\.pcf'
run survey tests/pcf/plant-riser-cap.pcf --open 1x9
expect_err survey_open_bad_value 2 '--open: "1x9" is not a component.s line \(allowed: LINE, or FILE:LINE'
run survey tests/pcf/plant-riser-cap.pcf --open 19 --mu 0
if [ "$RC" -eq 0 ] && grep -q 'Taken out of the line to insert the robot: .*plant-riser-cap.pcf:19' "$OUT"; then ok survey_open_line
else fail survey_open_line "$(rc_why 0); $(head -c 300 "$OUT")"; fi
run import tests/pcf/tee-reducer.pcf --branch 25:end1
expect_err import_branch_entry_port 2 '--branch: 25:end1: the route enters the TEE at line 25 through that port'
run import "$PCF" --schedule 41
expect_err import_bad_schedule 2 '--schedule: "41" is not an ASME B36.10M/B36.19M schedule'
run import "$PCF" --tolerance-mm 0
expect_err import_bad_tolerance 2 '--tolerance-mm: 0 is outside the allowed range \[0\.001, 100\] mm'
run import tests/bad/pcf_truncated.pcf -o "$TMP/never.json"
if [ "$RC" -eq 2 ] && [ ! -e "$TMP/never.json" ]; then ok import_bad_writes_nothing
else fail import_bad_writes_nothing "$(rc_why 2); file written: $([ -e "$TMP/never.json" ] && echo yes || echo no)"; fi
# The real plant files (skipped when ../shared/data/pcf is absent): info, paths and check run.
REAL="$SRC/../shared/data/pcf"
if [ -d "$REAL" ]; then
  for f in "$REAL"/*.pcf; do
    b=$(basename "$f" .pcf)
    for cmd in info paths check; do
      # check at three rolls: the full sweep of every real PCF is tests/cli/step_independence.py's
      # (and under the sanitizers a sweep of 120 rolls would take minutes).
      if [ "$cmd" = check ]; then run "$cmd" "$f" --mu 0,45,90; else run "$cmd" "$f"; fi
      if [ "$cmd" = check ] && [ "$RC" -le 1 ]; then ok "real_pcf/$b/$cmd"
      elif [ "$RC" -eq 0 ]; then ok "real_pcf/$b/$cmd"
      else fail "real_pcf/$b/$cmd" "$(rc_why 0); stderr: $(short "$(stderr_flat)")"; fi
    done
  done
else
  printf 'skip real_pcf: %s is absent\n' "$REAL"
fi

# ---------------------------------------------------------------------------------------------
# 4c. Deterministic output: the same inputs give byte-identical JSON and CSV, whatever the number
#     of threads.
# ---------------------------------------------------------------------------------------------
det() { # NAME ARGS...: runs twice, compares stdout
  local name=$1; shift
  run "$@"; local rc1=$RC; cp "$OUT" "$TMP/det1"
  run "$@"; local rc2=$RC; cp "$OUT" "$TMP/det2"
  if [ "$rc1" -gt 1 ] || [ "$rc2" -ne "$rc1" ]; then fail "deterministic_$name" "exit $rc1 then $rc2"
  elif [ ! -s "$TMP/det1" ]; then fail "deterministic_$name" "no output"
  elif ! cmp -s "$TMP/det1" "$TMP/det2"; then fail "deterministic_$name" "outputs differ: $(cmp "$TMP/det1" "$TMP/det2" | head -1)"
  else ok "deterministic_$name"; fi
}
det info_json info networks/tee-run-cap-nps10.json --json
det paths_json paths "$NET" --mu all --json
det envelope_csv envelope networks/plant-riser-nps10.json --mu 0,45 --csv
det check_json check networks/plant-riser-nps10.json --mu 0,40,80 --json
det simulate_json simulate "$NET" --mu 30 --json
det import_json import tests/pcf/tee-reducer.pcf
# Eight rolls, so that both threads take several (all 120 take ~2 min under AddressSanitizer,
# past the run limit: a time-out is reported as such, not as a difference).
run check networks/plant-riser-nps10.json --mu 0,15,30,45,60,75,90,105 --json --jobs 1
rc1=$RC; cp "$OUT" "$TMP/j1"
run check networks/plant-riser-nps10.json --mu 0,15,30,45,60,75,90,105 --json --jobs 2
rc2=$RC; cp "$OUT" "$TMP/j2"
if [ "$rc1" -ne 0 ] || [ "$rc2" -ne 0 ]; then
  fail deterministic_check_threads "exit $rc1 (--jobs 1), $rc2 (--jobs 2), expected 0"
elif [ -s "$TMP/j1" ] && cmp -s "$TMP/j1" "$TMP/j2"; then ok deterministic_check_threads
else fail deterministic_check_threads "--jobs 1 and --jobs 2 differ: $(cmp "$TMP/j1" "$TMP/j2" | head -1)"; fi
d=$(fresh_dir "sim-csv")
run simulate "$NET" --mu 30 --csv "$d/a.csv"
run simulate "$NET" --mu 30 --csv "$d/b.csv"
if [ -s "$d/a.csv" ] && cmp -s "$d/a.csv" "$d/b.csv"; then ok deterministic_simulate_csv
else fail deterministic_simulate_csv "CSV files differ or are missing"; fi

# ---------------------------------------------------------------------------------------------
# 4d. Output safety: a symlink where output goes is replaced, never written through.
# ---------------------------------------------------------------------------------------------
d=$(fresh_dir "symlinks")
printf 'precious\n' >"$d/victim.txt"
ln -s "$d/victim.txt" "$d/net.json"
run import "$PCF" -o "$d/net.json"
if [ "$RC" -eq 0 ] && [ "$(cat "$d/victim.txt")" = precious ] && [ -f "$d/net.json" ] && [ ! -L "$d/net.json" ]; then
  ok import_output_symlink_replaced
else fail import_output_symlink_replaced "exit $RC; victim: $(head -c 40 "$d/victim.txt")"; fi
ln -s "$d/victim.txt" "$d/centre.csv"
run export "$NET" --centerline "$d/centre.csv"
if [ "$RC" -eq 0 ] && [ "$(cat "$d/victim.txt")" = precious ] && [ ! -L "$d/centre.csv" ]; then ok export_output_symlink_replaced
else fail export_output_symlink_replaced "exit $RC; victim: $(head -c 40 "$d/victim.txt")"; fi
# A folder pipeclimb wrote, with a symlink planted in place of one of its files: the next run
# replaces the folder whole and never writes through the link.
run render "$NET" --out "$d/render" --what overview
rm -f "$d/render/overview.png"
ln -s "$d/victim.txt" "$d/render/overview.png"
run render "$NET" --out "$d/render" --what overview
if [ "$RC" -eq 0 ] && [ "$(cat "$d/victim.txt")" = precious ] && [ -f "$d/render/overview.png" ] && [ ! -L "$d/render/overview.png" ] && \
   [ "$(dir_junk "$d" | tr ' ' '\n' | grep -c '^\.')" -eq 0 ]; then ok render_out_symlink_not_followed
else fail render_out_symlink_not_followed "exit $RC; victim: $(head -c 40 "$d/victim.txt"); left: $(dir_junk "$d")"; fi

# ---------------------------------------------------------------------------------------------
# 5. Nothing stray left in the working directory the binary ran in.
# ---------------------------------------------------------------------------------------------
AFTER=$(snapshot)
if [ "$BEFORE" = "$AFTER" ]; then
  ok no_stray_files_in_working_directory
else
  fail no_stray_files_in_working_directory \
    "new entries: $(diff <(printf '%s\n' "$BEFORE") <(printf '%s\n' "$AFTER") | grep '^>' | tr '\n' ' ')"
fi

printf '%d passed, %d failed\n' "$PASS" "$FAIL"
[ "$FAIL" -eq 0 ]
