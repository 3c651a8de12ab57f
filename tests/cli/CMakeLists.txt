stripes_gtest(test_cli LABELS regression SOURCES test_cli.cpp)
stripes_gtest(test_config LABELS regression SOURCES test_config.cpp)
# docs/options.md is generated from the options registry; the check is exact (regenerate with --write).
add_test(NAME cli.options_reference
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/options_reference.py $<TARGET_FILE:stripes_cmd>
          ${CMAKE_SOURCE_DIR}/docs/options.md)
set_tests_properties(cli.options_reference PROPERTIES LABELS regression)
# issue 18: no function of a command (src/apps) is over 80 lines
add_test(NAME cli.function_length
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/function_length.py 80 ${CMAKE_SOURCE_DIR}/src/apps)
set_tests_properties(cli.function_length PROPERTIES LABELS regression)
