#include "stripes/cg/stripe_window.hpp"

#include <algorithm>
#include <cmath>

#include "stripes/cg/stripes.hpp"
#include "stripes/cg/sums.hpp"

namespace stripes::cg {

WindowFlow window_flow(const std::vector<double>& st, const std::vector<double>& ux, const std::vector<double>& ov,
                       double t0, double t1, double half_block, double tol) {
  WindowFlow w;
  double rel = 0;
  w.state = flow_state(st, ux, t0 - half_block, t1 + half_block, tol, &rel);
  w.velocity_change = rel;
  double u_first = NAN, u_last = NAN;
  for (std::size_t i = 0; i < st.size() && i < ux.size(); ++i)
    if (st[i] >= t0 - half_block && st[i] <= t1 + half_block) u_last = ux[i], u_first = std::isnan(u_first) ? ux[i] : u_first;
  w.u_first = u_first, w.u_last = u_last;
  // the overlap rule matters where the result comes from: up to the window's last block
  double max_overlap = 0, max_overlap_run = 0;
  for (std::size_t i = 0; i < ov.size() && i < st.size(); ++i) {
    max_overlap_run = std::max(max_overlap_run, ov[i]);
    if (st[i] <= t1 + half_block) max_overlap = std::max(max_overlap, ov[i]);
  }
  w.max_overlap = max_overlap, w.max_overlap_run = max_overlap_run;
  return w;
}

YzFields yz_fields(const Accumulator& a, const std::vector<double>& block_t, long every) {
  YzFields y;
  const std::size_t B = block_t.size();
  const std::size_t C = static_cast<std::size_t>(a.grid().cells());
  for (std::size_t b = every - 1; b < B; b += every) {
    y.t.push_back(block_t[b]);
    for (std::size_t c = 0; c < C; ++c) {
      const CellSums s(a.block_sums()[b], static_cast<int>(c), a.block_samples()[b], CellSums::Mean::quotient);
      y.phi.push_back(s.density());
      y.u.push_back(s.velocity()[0]);
    }
  }
  return y;
}

}  // namespace stripes::cg
