// CSV rows carry every double exactly: a reader gets back the bits the solver had.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "stripes/io/csv.hpp"

TEST(Csv, EveryDoubleReadsBackBitwise) {
  const std::string path = (std::filesystem::temp_directory_path() / ("stripes_csv_" + std::to_string(::getpid()) + ".csv")).string();
  const std::vector<double> v = {0.1 + 0.2, -0.463351167779532 + 1e-17, std::nextafter(1.0, 2.0), 6.02214076e23,
                                 std::numeric_limits<double>::denorm_min(), -1.0 / 3.0};
  {
    stripes::io::Csv csv(path, {"a", "b", "c", "d", "e", "f", "word"});
    csv.row(v, {"stable"});
    csv.commit();
  }
  std::ifstream in(path);
  std::string head, line;
  std::getline(in, head);
  std::getline(in, line);
  EXPECT_EQ(head, "a,b,c,d,e,f,word");
  std::stringstream row(line);
  std::string cell;
  for (double x : v) {
    ASSERT_TRUE(std::getline(row, cell, ','));
    EXPECT_EQ(std::strtod(cell.c_str(), nullptr), x) << cell;
  }
  ASSERT_TRUE(std::getline(row, cell, ','));
  EXPECT_EQ(cell, "stable");
  std::filesystem::remove(path);
}
