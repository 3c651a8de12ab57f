// The Point schema's part of docs/output.md, generated (stability/point_schema.hpp):
//   point_schema_doc dispersion-h5    the table of the /dispersion datasets of `stripes dispersion`
//   point_schema_doc dispersion-csv   the header of its CSV
// tests/stability/point_schema_documented.py compares it with docs/output.md (and --write puts it there).
#include <cstdio>
#include <string>
#include <string_view>

#include "stripes/stability/point_schema.hpp"

namespace {

using namespace stripes::stability;

std::string cell(std::string s) {  // markdown table cell: a literal | is escaped
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

const char* storage_name(Storage s) {
  switch (s) {
    case Storage::real: return "float64";
    case Storage::flag: return "float64 1.0/0.0";
    case Storage::integer: return "int64";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc == 2 ? argv[1] : "";
  if (what == "dispersion-h5") {
    std::printf("| dataset | shape | units | content |\n|---|---|---|---|\n");
    for (const std::string_view name : dispersion_h5_columns()) {
      const PointColumn& c = point_column(name);
      std::printf("| `/dispersion/%s` | (K) | %s | %s: %s |\n", c.name, c.unit, storage_name(c.storage),
                  cell(c.description).c_str());
    }
    return 0;
  }
  if (what == "dispersion-csv") {
    std::string header;
    for (const std::string_view name : dispersion_csv_columns()) {
      if (!header.empty()) header += ',';
      header += name;
    }
    std::printf("CSV: header `%s`, one row per k.\n", header.c_str());
    return 0;
  }
  std::fprintf(stderr, "usage: point_schema_doc dispersion-h5 | dispersion-csv\n");
  return 2;
}
