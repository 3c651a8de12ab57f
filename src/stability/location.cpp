#include "stripes/stability/location.hpp"

#include <algorithm>

namespace stripes::stability {

Location locate_samples(const Eigen::VectorXd& z, const Eigen::VectorXd& f2, double depth, double surface_depth) {
  Location l;
  const Eigen::Index n = z.size();
  double total = 0, moment = 0, top = 0;
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const double dz = z(i + 1) - z(i);
    const double a = f2(i), b = f2(i + 1);
    const double za = depth - z(i), zb = depth - z(i + 1);  // depths below the surface
    total += dz * (a + b) / 2;
    moment += dz * (za * a + zb * b) / 2;
    // The part of this interval with ζ < δ, the integrand linear across it.
    const double lo = std::max(z(i), depth - surface_depth), hi = z(i + 1);
    if (hi > lo) {
      auto f = [&](double x) { return a + (b - a) * (x - z(i)) / dz; };
      top += (hi - lo) * (f(lo) + f(hi)) / 2;
    }
  }
  l.norm = total;
  if (total > 0) l.centroid = moment / total, l.top_fraction = top / total;
  return l;
}

ModeLocation locate(const model::ColumnModel& m, const Eigen::VectorXcd& q, double surface_depth, int samples) {
  const auto& col = m.column();
  const auto& L = m.layout();
  const double h = col.depth();
  const Eigen::VectorXd z = Eigen::VectorXd::LinSpaced(std::max(samples, 2), 0.0, h);
  const Eigen::MatrixXd Pn = col.node_interpolation(z), Pf = col.flux_interpolation(z);
  Eigen::VectorXd vel = Eigen::VectorXd::Zero(z.size());
  for (int c = 0; c < 3; ++c) vel += (Pn * q.segment(L.vel(c, 0), L.nn)).cwiseAbs2();
  const Eigen::VectorXd sc = (Pf * q.segment(L.scalar(0), L.nf)).cwiseAbs2();
  return {locate_samples(z, vel, h, surface_depth), locate_samples(z, sc, h, surface_depth)};
}

}  // namespace stripes::stability
