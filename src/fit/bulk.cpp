#include "stripes/fit/bulk.hpp"

#include <stdexcept>

#include "stripes/fit/cells.hpp"

namespace stripes::fit {

std::vector<cg::BulkSeries> bulk_series(const cg::Accumulator& a, const std::vector<double>& block_t, double exclude_base,
                                        double exclude_top) {
  if (block_t.size() != a.block_sums().size()) throw std::invalid_argument("bulk_series: one time per block expected");
  std::vector<cg::BulkSeries> s = {{"I", {}, {}}, {"mu", {}, {}}, {"phi", {}, {}}};
  const cg::Grid& g = a.grid();
  for (std::size_t b = 0; b < a.block_sums().size(); ++b) {
    if (a.block_samples()[b] != a.block()) continue;  // the last block may be partial
    const cg::Fields f = cg::derive(a.block_sums()[b], a.block_samples()[b], g.cells());
    const std::vector<Cell> c = cells_of(f, g);
    double n = 0, I = 0, mu = 0, phi = 0;
    for (int i : select_cells(c, f, g, exclude_base, exclude_top))
      if (c[i].valid && c[i].I > 0) n += 1, I += c[i].I, mu += c[i].mu, phi += c[i].phi;
    if (n == 0) continue;
    const double v[3] = {I / n, mu / n, phi / n};
    for (int k = 0; k < 3; ++k) s[k].t.push_back(block_t[b]), s[k].value.push_back(v[k]);
  }
  return s;
}

}  // namespace stripes::fit
