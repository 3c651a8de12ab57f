#pragma once
// Points as HDF5 datasets and CSV rows, one column each as the Point schema declares it
// (stability/point_schema.hpp): name, storage, units, description, value.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "stripes/io/h5.hpp"
#include "stripes/stability/point_schema.hpp"

namespace stripes::apps {

// One dataset <group>/<name> of length points.size() per column named, in that order.
void write_point_columns(io::H5File& f, const std::string& group, const std::vector<stability::Point>& points,
                         std::span<const std::string_view> columns);
// A CSV at path (committed) with those columns as header and one row per point; the columns with a
// word (the verdict) must come last.
void write_point_csv(const std::string& path, const std::vector<stability::Point>& points,
                     std::span<const std::string_view> columns);

}  // namespace stripes::apps
