stripes_gtest(test_hardening LABELS regression SOURCES test_hardening.cpp)
