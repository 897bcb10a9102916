add_test(NAME report_html COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR})
add_test(NAME report_equals_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_records_test.sh $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR})
set_tests_properties(report_html report_equals_cli PROPERTIES LABELS heavy)
