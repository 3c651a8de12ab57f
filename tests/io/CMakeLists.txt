stripes_gtest(test_h5 LABELS unit SOURCES test_h5.cpp)
stripes_gtest(test_process LABELS unit SOURCES test_process.cpp)
stripes_gtest(test_case PETSC LABELS unit SOURCES test_case.cpp)
stripes_gtest(test_csv LABELS unit SOURCES test_csv.cpp)
