# CLI tests: the bad-input corpus in tests/bad/ (manifest tests/bad/expected.tsv), option errors,
# "nothing written on exit 2", and positive checks of info/export/--version/--help.
add_test(NAME cli_bad_inputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_cli_tests.sh $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR})
# Hostile-user cases: --out rule, error rows, signals, option values, input limits, failed writes.
add_test(NAME cli_hardening
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hardening_tests.sh $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR})
