stripes_gtest(test_h5 LABELS unit SOURCES test_h5.cpp)
stripes_gtest(test_process LABELS unit SOURCES test_process.cpp)
stripes_gtest(test_case PETSC LABELS unit SOURCES test_case.cpp)
