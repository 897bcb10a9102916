# CLI tests: the bad-input corpus in tests/bad/ (manifest tests/bad/expected.tsv), option errors,
# "nothing written on exit 2", and positive checks of info/export/--version/--help.
add_test(NAME cli_bad_inputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_cli_tests.sh $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR})
# Hostile-user cases: --out rule, error rows, signals, option values, input limits, failed writes.
add_test(NAME cli_hardening
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hardening_tests.sh $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR})
# The verdicts do not depend on the search spacing: check --json at --step-mm 1, 2, 5 and 10 on
# every shipped network (issue 15). The real PCFs are not in it yet: revit-r2p_sample.pcf still
# differs at mu 89-91 near a fold at its first reducing tee (README "Known limits"); run
# tests/cli/step_independence.py on ../shared/data/pcf/*.pcf to see it.
add_test(NAME step_independence
  COMMAND bash -c "exec python3 ${CMAKE_CURRENT_SOURCE_DIR}/step_independence.py $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR}/networks/*.json --mu all"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(step_independence PROPERTIES LABELS heavy TIMEOUT 1800)
