#pragma once
// CSV with a header line, written under a temporary name and committed (made durable, renamed) like
// the HDF5 results.
#include <fstream>
#include <string>
#include <vector>

namespace stripes::io {

class Csv {
 public:
  Csv(const std::string& path, const std::vector<std::string>& header);
  ~Csv();
  void row(const std::vector<double>& values);
  // Numbers, then words (e.g. a verdict) in the trailing columns.
  void row(const std::vector<double>& values, const std::vector<std::string>& words);
  void commit();

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
  int cleanup_ = -1;
};

}  // namespace stripes::io
