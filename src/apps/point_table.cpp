#include "point_table.hpp"

#include "stripes/io/csv.hpp"
#include "stripes/io/error.hpp"

namespace stripes::apps {

using stability::PointColumn;
using stability::Storage;

void write_point_columns(io::H5File& f, const std::string& group, const std::vector<stability::Point>& points,
                         std::span<const std::string_view> columns) {
  for (const std::string_view name : columns) {
    const PointColumn& c = stability::point_column(name);
    const std::string path = group + "/" + c.name;
    if (c.storage == Storage::integer) {
      std::vector<long long> v;
      for (const auto& p : points) v.push_back(static_cast<long long>(c.get(p)));
      f.write(path, v, c.unit, c.description);
    } else {
      std::vector<double> v;
      for (const auto& p : points) v.push_back(c.get(p));
      f.write(path, v, c.unit, c.description);
    }
  }
}

void write_point_csv(const std::string& path, const std::vector<stability::Point>& points,
                     std::span<const std::string_view> columns) {
  std::vector<const PointColumn*> numbers, words;
  std::vector<std::string> header;
  for (const std::string_view name : columns) {
    const PointColumn& c = stability::point_column(name);
    if (!c.word && !words.empty())
      throw io::InternalError("CSV of points: number column '" + std::string(c.name) + "' after a word column");
    (c.word ? words : numbers).push_back(&c);
    header.emplace_back(c.name);
  }
  io::Csv csv(path, header);
  std::vector<double> values;
  std::vector<std::string> text;
  for (const auto& p : points) {
    values.clear(), text.clear();
    for (const PointColumn* c : numbers) values.push_back(c->get(p));
    for (const PointColumn* c : words) text.push_back(c->word(p));
    csv.row(values, text);
  }
  csv.commit();
}

}  // namespace stripes::apps
