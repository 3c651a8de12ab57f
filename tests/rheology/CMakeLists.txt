# Rheology library (pure C++ + Eigen): laws, derivatives, well-posedness criteria, conventions.
stripes_gtest(test_rheology_friction LABELS unit SOURCES test_friction.cpp)
stripes_gtest(test_rheology_dilatancy LABELS unit SOURCES test_dilatancy.cpp)
stripes_gtest(test_rheology_wellposed LABELS verification SOURCES test_wellposed.cpp)
stripes_gtest(test_rheology_conventions LABELS verification SOURCES test_conventions.cpp)
stripes_gtest(test_rheology_stress LABELS unit SOURCES test_stress.cpp)
