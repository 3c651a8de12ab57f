stripes_gtest(test_cg_kernel LABELS unit SOURCES test_kernel.cpp)
stripes_gtest(test_cg_dem LABELS verification SOURCES test_dem.cpp)
stripes_gtest(test_cg_lammps LABELS verification SOURCES test_lammps.cpp)
stripes_gtest(test_cg_stripes LABELS unit SOURCES test_stripes.cpp)
