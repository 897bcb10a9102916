# CLI tests: the bad-input corpus in tests/bad/ (manifest tests/bad/expected.tsv), option errors,
# "nothing written on exit 2", and positive checks of info/export/--version/--help.
add_test(NAME cli_bad_inputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_cli_tests.sh $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR})
# Hostile-user cases: --out rule, error rows, signals, option values, input limits, failed writes.
add_test(NAME cli_hardening
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hardening_tests.sh $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR})
# The verdicts do not depend on the search spacing: check --json at --step-mm 1, 2, 5 and 10 on
# every shipped network and, when ../shared/data/pcf is there, every real PCF (issue 15).
add_test(NAME step_independence
  COMMAND bash -c "shopt -s nullglob; exec python3 ${CMAKE_CURRENT_SOURCE_DIR}/step_independence.py $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR}/networks/*.json ${PROJECT_SOURCE_DIR}/../shared/data/pcf/*.pcf --mu all"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(step_independence PROPERTIES LABELS heavy TIMEOUT 1800)
