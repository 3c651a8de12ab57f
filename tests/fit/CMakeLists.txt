stripes_gtest(test_fit LABELS unit SOURCES test_fit.cpp)
stripes_gtest(test_fit_cli LABELS verification SOURCES test_fit_cli.cpp)
stripes_gtest(test_fit_cells_yz LABELS unit SOURCES test_cells_yz.cpp)
stripes_gtest(test_fit_source LABELS unit SOURCES test_source.cpp)
