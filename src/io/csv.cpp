#include "stripes/io/csv.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "stripes/io/error.hpp"
#include "stripes/io/files.hpp"
#include "stripes/io/signals.hpp"

namespace stripes::io {

Csv::Csv(const std::string& path, const std::vector<std::string>& header)
    : path_(path), tmp_(temporary_name(path)) {
  out_.open(tmp_);
  if (!out_) throw InternalError("cannot create CSV file '" + tmp_ + "'");
  cleanup_ = remove_on_signal(tmp_);
  for (std::size_t i = 0; i < header.size(); ++i) out_ << (i ? "," : "") << header[i];
  out_ << "\n";
  out_.precision(17);  // max_digits10: every double reads back bitwise
}

Csv::~Csv() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
  forget_on_signal(cleanup_);
}

void Csv::row(const std::vector<double>& values) { row(values, {}); }

void Csv::row(const std::vector<double>& values, const std::vector<std::string>& words) {
  for (std::size_t i = 0; i < values.size(); ++i) out_ << (i ? "," : "") << values[i];
  for (std::size_t i = 0; i < words.size(); ++i) out_ << (values.empty() && i == 0 ? "" : ",") << words[i];
  out_ << "\n";
}

void Csv::commit() {
  out_.close();
  if (out_.fail()) throw InternalError("cannot write CSV file '" + tmp_ + "'");
  commit_file(tmp_, path_);
  committed_ = true;
}

}  // namespace stripes::io
