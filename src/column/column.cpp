#include "stripes/column/column.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "stripes/column/lagrange.hpp"
#include "stripes/column/stencil.hpp"

namespace stripes::column {
namespace {

std::string fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

// The operators in the reference coordinate ξ, before the metric dz/dξ is applied.
struct XiOperators {
  Eigen::MatrixXd n2f, n2f_d, f2n, f2n_d, n_d, f_d;
  Eigen::RowVectorXd f2s, f2s_d, f2s_dd, n_surface_dd;  // at ξ = 1; dd: second derivative
  Eigen::RowVectorXd f_top;  // the top flux point's value from the flux points below it
};

// Padded with a zero for the top point itself, so that f_top · f is the prediction for f(top).
Eigen::RowVectorXd top_from_below(const Eigen::MatrixXd& w) {
  Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(w.cols() + 1);
  r.head(w.cols()) = w.row(0);
  return r;
}

XiOperators spectral(const Eigen::VectorXd& xin, const Eigen::VectorXd& xif) {
  XiOperators o;
  o.n_d = differentiation_matrix(xin);
  o.f_d = differentiation_matrix(xif);  // of the flux polynomial (degree n−1)
  o.n2f = interpolation_matrix(xin, xif);
  o.f2n = interpolation_matrix(xif, xin);
  o.n2f_d = o.n2f * o.n_d;
  o.f2n_d = o.f2n * o.f_d;
  o.f2s = interpolation_matrix(xif, Eigen::VectorXd::Ones(1)).row(0);
  o.f2s_d = o.f2s * o.f_d;
  o.f2s_dd = o.f2s_d * o.f_d;
  o.n_surface_dd = (o.n_d * o.n_d).row(xin.size() - 1);
  const Eigen::Index nf = xif.size();
  o.f_top = top_from_below(interpolation_matrix(xif.head(nf - 1), xif.tail(1)));
  return o;
}

XiOperators local(const Eigen::VectorXd& xin, const Eigen::VectorXd& xif, int p) {
  XiOperators o;
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(1);
  o.n2f = local_operator(xin, xif, 0, p);
  o.n2f_d = local_operator(xin, xif, 1, p);
  o.f2n = local_operator(xif, xin, 0, p);
  o.f2n_d = local_operator(xif, xin, 1, p);
  o.n_d = local_operator(xin, xin, 1, p);
  o.f_d = local_operator(xif, xif, 1, p);
  o.f2s = local_operator(xif, one, 0, p).row(0);
  o.f2s_d = local_operator(xif, one, 1, p).row(0);
  o.f2s_dd = local_operator(xif, one, 2, p).row(0);
  o.n_surface_dd = local_operator(xin, one, 2, p).row(0);
  const Eigen::Index nf = xif.size();
  o.f_top = top_from_below(local_operator(xif.head(nf - 1), xif.tail(1), 0, p));
  return o;
}

}  // namespace

Map parse_map(const std::string& name) {
  if (name == "linear") return Map::linear;
  if (name == "sqrt") return Map::sqrt_surface;
  if (name == "layer") return Map::layer;
  throw std::invalid_argument("column map '" + name + "': expected linear, sqrt or layer");
}

std::string map_name(Map m) {
  switch (m) {
    case Map::linear: return "linear";
    case Map::sqrt_surface: return "sqrt";
    case Map::layer: return "layer";
  }
  return "?";
}

double layer_beta(double layer, double depth) {
  if (!(depth > 0)) throw std::invalid_argument("column depth must be > 0");
  if (!(layer > depth / 1024 && layer <= depth / 4))
    throw std::invalid_argument("layer map: layer thickness " + fmt(layer) + " d must satisfy depth/1024 = " +
                                fmt(depth / 1024) + " d < layer <= depth/4 = " + fmt(depth / 4) +
                                " d (depth/4 is the sqrt map)");
  // S(1/2) = β/2 + (1 − β)/32 = sqrt(δ/h).
  return std::min(1.0, (32.0 * std::sqrt(layer / depth) - 1.0) / 15.0);
}

double layer_for(double k, double depth) {
  if (!(depth > 0)) throw std::invalid_argument("column depth must be > 0");
  k = std::abs(k);
  // δ = sqrt(h/k)/3, between h/512 (twice the layer map's limit h/1024, where β = 0) and h/4 (the
  // sqrt map, taken for k <= 16/(9h)). Measured basis: docs/numerics.md "Resolution that follows the
  // surface layer".
  const double lo = depth / 512, hi = depth / 4;
  if (!(k > 0)) return hi;
  return std::clamp(std::sqrt(depth / k) / 3.0, lo, hi);
}

Method parse_method(const std::string& name) {
  if (name == "chebyshev") return Method::chebyshev;
  if (name == "fd2") return Method::fd2;
  if (name == "fd4") return Method::fd4;
  throw std::invalid_argument("column method '" + name + "': expected chebyshev, fd2 or fd4");
}

std::string method_name(Method m) {
  switch (m) {
    case Method::chebyshev: return "chebyshev";
    case Method::fd2: return "fd2";
    case Method::fd4: return "fd4";
  }
  return "?";
}

int design_order(Method m) { return m == Method::fd2 ? 2 : m == Method::fd4 ? 4 : 0; }

// Map::layer: h − z = h S(t)², S = βt + (1 − β)t⁵, t = 1 − ξ (a polynomial: z is of degree 10 in ξ).
double Column::z_of(double xi) const {
  switch (map_) {
    case Map::linear: return h_ * xi;
    case Map::sqrt_surface: return h_ * xi * (2.0 - xi);
    case Map::layer: {
      const double t = 1.0 - xi, S = beta_ * t + (1.0 - beta_) * std::pow(t, 5);
      return h_ * (1.0 - S) * (1.0 + S);
    }
  }
  return 0.0;
}
double Column::xi_of(double z) const {
  const double s = std::sqrt(std::max(0.0, (h_ - z) / h_));  // = S(t)
  switch (map_) {
    case Map::linear: return z / h_;
    case Map::sqrt_surface: return 1.0 - s;
    case Map::layer: {
      // S is increasing on [0, 1] (S' >= β > 0) and convex: Newton from t = 1 approaches monotonically
      // from above; a bracket guards the iterates.
      if (s >= 1.0) return 0.0;
      double t = 1.0, lo = 0.0, hi = 1.0;
      for (int it = 0; it < 200; ++it) {
        const double t4 = std::pow(t, 4), S = beta_ * t + (1.0 - beta_) * t4 * t - s;
        if (S > 0) hi = t; else lo = t;
        double next = t - S / (beta_ + 5.0 * (1.0 - beta_) * t4);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (std::abs(next - t) <= 1e-16 * std::max(t, 1e-300)) return 1.0 - next;
        t = next;
      }
      return 1.0 - t;
    }
  }
  return 0.0;
}
double Column::dz_dxi(double xi) const {
  switch (map_) {
    case Map::linear: return h_;
    case Map::sqrt_surface: return 2.0 * h_ * (1.0 - xi);
    case Map::layer: {  // 2h S S'
      const double t = 1.0 - xi, t4 = std::pow(t, 4);
      return 2.0 * h_ * (beta_ * t + (1.0 - beta_) * t4 * t) * (beta_ + 5.0 * (1.0 - beta_) * t4);
    }
  }
  return 0.0;
}

Column::Column(int degree, double depth, MapSpec spec, Method method)
    : n_(degree), h_(depth), map_(spec.map), method_(method) {
  const int p = design_order(method);
  if (map_ == Map::layer) {
    layer_ = spec.layer;
    beta_ = layer_beta(spec.layer, depth);
  } else if (spec.layer != 0.0) {
    throw std::invalid_argument("column map " + map_name(map_) + " takes no layer thickness (only the layer map does)");
  }
  if (degree < 2) throw std::invalid_argument("column degree must be >= 2");
  // The widest stencil (a second derivative at the surface) takes p + 2 flux points.
  if (p > 0 && degree < p + 2)
    throw std::invalid_argument("column " + method_name(method) + " needs at least " + std::to_string(p + 2) + " cells");
  if (!(depth > 0)) throw std::invalid_argument("column depth must be > 0");
  if (p == 0) {
    xin_ = chebyshev_lobatto(n_);
    xif_ = chebyshev_gauss(n_);
  } else {
    xin_ = Eigen::VectorXd::LinSpaced(n_ + 1, 0.0, 1.0);
    xif_ = (xin_.head(n_) + xin_.tail(n_)) / 2.0;
  }
  zn_.resize(n_ + 1);
  zf_.resize(n_);
  for (int j = 0; j <= n_; ++j) zn_(j) = z_of(xin_(j));
  for (int m = 0; m < n_; ++m) zf_(m) = z_of(xif_(m));

  const XiOperators o = p == 0 ? spectral(xin_, xif_) : local(xin_, xif_, p);
  n2f_ = o.n2f;
  f2n_ = o.f2n;

  Eigen::VectorXd inv_metric_f(n_), inv_metric_n(n_ + 1);
  for (int m = 0; m < n_; ++m) inv_metric_f(m) = 1.0 / dz_dxi(xif_(m));
  for (int j = 0; j <= n_; ++j) inv_metric_n(j) = dz_dxi(xin_(j)) > 0 ? 1.0 / dz_dxi(xin_(j)) : 0.0;

  n2f_dz_ = inv_metric_f.asDiagonal() * o.n2f_d;
  f2n_dz_ = inv_metric_n.asDiagonal() * o.f2n_d;
  n_dz_ = inv_metric_n.asDiagonal() * o.n_d;
  f_dz_ = inv_metric_f.asDiagonal() * o.f_d;

  f2s_ = o.f2s;
  f_top_ = o.f_top;
  if (map_ == Map::linear) {
    f2s_dz_ = o.f2s_d / h_;
  } else {
    // dz/dξ = 2h S S' vanishes at the surface, where S ≈ β t (β = 1 for the sqrt map): df/dz ->
    // -f''(1)/(2hβ²) for f even in t = 1-ξ (L'Hôpital: z''(1) = -2hβ²).
    const double beta = map_ == Map::layer ? beta_ : 1.0;
    const double z2 = 2.0 * h_ * beta * beta;
    f2s_dz_ = -o.f2s_dd / z2;
    f2n_dz_.row(n_) = f2s_dz_;
    n_dz_.row(n_) = -o.n_surface_dd / z2;
  }

  // Quadrature: ∫_0^h f dz = ∫_0^1 f(ξ) z'(ξ) dξ.
  if (p == 0) {
    // The integrand is a polynomial of degree n+1 (linear, sqrt maps) or n+9 (layer map, z' of
    // degree 9): n+2 or n+6 Gauss points are exact.
    const int extra = map_ == Map::layer ? 4 : 0;
    Eigen::VectorXd gx, gw;
    gauss_legendre(n_ + 2 + extra, 0.0, 1.0, gx, gw);
    const Eigen::MatrixXd Lg = interpolation_matrix(xin_, gx);
    wn_ = Eigen::RowVectorXd::Zero(n_ + 1);
    for (int q = 0; q < gx.size(); ++q) wn_ += gw(q) * dz_dxi(gx(q)) * Lg.row(q);
  } else {
    wn_ = local_quadrature(xin_, p, [this](double xi) { return dz_dxi(xi); });
  }
}

Eigen::MatrixXd Column::node_interpolation(const Eigen::VectorXd& z) const {
  Eigen::VectorXd xi(z.size());
  for (int i = 0; i < z.size(); ++i) xi(i) = xi_of(z(i));
  const int p = design_order(method_);
  return p == 0 ? interpolation_matrix(xin_, xi) : local_operator(xin_, xi, 0, p);
}

Eigen::MatrixXd Column::flux_interpolation(const Eigen::VectorXd& z) const {
  Eigen::VectorXd xi(z.size());
  for (int i = 0; i < z.size(); ++i) xi(i) = xi_of(z(i));
  const int p = design_order(method_);
  return p == 0 ? interpolation_matrix(xif_, xi) : local_operator(xif_, xi, 0, p);
}

}  // namespace stripes::column
