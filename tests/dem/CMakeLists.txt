stripes_gtest(test_dem_contact LABELS unit SOURCES test_contact.cpp)
stripes_gtest(test_dem_system LABELS unit SOURCES test_system.cpp)
stripes_gtest(test_dem_run LABELS regression SOURCES test_run.cpp)
stripes_gtest(test_dem_neighbour LABELS unit SOURCES test_neighbour.cpp)
