add_test(NAME report_html COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR})
