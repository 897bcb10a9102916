# CLI tests: the bad-input corpus in tests/bad/ (manifest tests/bad/expected.tsv), option errors,
# "nothing written on exit 2", and positive checks of info/export/--version/--help.
add_test(NAME cli_bad_inputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_cli_tests.sh $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR})
# Hostile-user cases: --out rule, error rows, signals, option values, input limits, failed writes.
add_test(NAME cli_hardening
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hardening_tests.sh $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR})
# The longest tests start first under ctest -j (a fresh build has no timings of its own yet, and
# would start them last, in order: the run then waits on one of them alone at its end).
set_tests_properties(cli_hardening PROPERTIES COST 300)
set_tests_properties(cli_bad_inputs PROPERTIES COST 200)
# The verdicts do not depend on the search spacing: check --json at --step-mm 1, 2, 5 and 10 on
# every shipped network (issue 15), and on the real plant PCFs when ../shared/data/pcf is there
# (skipped, exit 77, when it is not).
add_test(NAME step_independence
  COMMAND bash -c "exec python3 ${CMAKE_CURRENT_SOURCE_DIR}/step_independence.py $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR}/networks/*.json --mu all"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(step_independence PROPERTIES LABELS heavy TIMEOUT 1800 COST 60)
# Between the integer rolls: at mu 30.6 and 30.8 on the tee network a roller's ray grazes the
# branch opening's edge and Newton fails at single points of a continuous equilibrium; stepping
# over them (docs/model.md §7) keeps every spacing on the same path to the same tilt failure. At
# 106.5 the body slides off the centred equilibrium, which reappears 28 mm on: a contact change
# bracketed by a long step must not land on it (the chassis margin was 14.21 at 1 mm, 14.63 at 5).
add_test(NAME step_independence_between_rolls
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/step_independence.py $<TARGET_FILE:pipeclimb>
          ${PROJECT_SOURCE_DIR}/networks/tee-run-cap-nps10.json --mu 30.6,30.8,31.0,106.5
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(step_independence_between_rolls PROPERTIES LABELS heavy TIMEOUT 600)
add_test(NAME step_independence_real_pcf
  COMMAND bash -c "shopt -s nullglob; f=(${PROJECT_SOURCE_DIR}/../shared/data/pcf/*.pcf); [ \${#f[@]} -gt 0 ] || exit 77; exec python3 ${CMAKE_CURRENT_SOURCE_DIR}/step_independence.py $<TARGET_FILE:pipeclimb> \"\${f[@]}\" --mu all"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(step_independence_real_pcf PROPERTIES LABELS heavy TIMEOUT 1800
                     SKIP_RETURN_CODE 77)
# Every real plant PCF surveyed at every orientation, its record checked against itself computed
# another way (skipped, exit 77, without ../shared/data/pcf).
add_test(NAME survey_real_pcf
  COMMAND bash -c "shopt -s nullglob; f=(${PROJECT_SOURCE_DIR}/../shared/data/pcf/*.pcf); [ \${#f[@]} -gt 0 ] || exit 77; exec python3 ${CMAKE_CURRENT_SOURCE_DIR}/survey_real_pcf.py $<TARGET_FILE:pipeclimb> \"\${f[@]}\""
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(survey_real_pcf PROPERTIES LABELS heavy TIMEOUT 1800 SKIP_RETURN_CODE 77)
