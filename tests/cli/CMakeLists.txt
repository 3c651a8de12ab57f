stripes_gtest(test_cli LABELS regression SOURCES test_cli.cpp)
stripes_gtest(test_config LABELS regression SOURCES test_config.cpp)
add_test(NAME cli.options_documented
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/options_documented.py $<TARGET_FILE:stripes_cmd> ${CMAKE_SOURCE_DIR}/docs)
set_tests_properties(cli.options_documented PROPERTIES LABELS regression)
# issue 18: no function of a command (src/apps) is over 80 lines
add_test(NAME cli.function_length
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/function_length.py 80 ${CMAKE_SOURCE_DIR}/src/apps)
set_tests_properties(cli.function_length PROPERTIES LABELS regression)
