stripes_gtest(test_cli LABELS regression SOURCES test_cli.cpp)
stripes_gtest(test_config LABELS regression SOURCES test_config.cpp)
