#pragma once
// The depth direction: a spectral column on 0 <= z <= h (z = 0 the base, z = h the free surface).
//
// Unknowns live at n+1 Chebyshev–Gauss–Lobatto nodes ("nodes", both ends included); stresses and
// the scalar fields (pressure, volume fraction) live at n Chebyshev–Gauss points ("flux points",
// interior only). Constitutive laws are therefore never evaluated at the free surface, where p = 0
// and γ̇ = 0 make I = γ̇/sqrt(p) a 0/0; surface values come from extrapolating the flux polynomial.
//
// The reference coordinate is ξ ∈ [0, 1]. Map::linear is z = h ξ. Map::sqrt_surface is
// h − z = h (1 − ξ)², so that s = 1 − ξ = sqrt((h − z)/h): functions with a sqrt(h − z) part, such as
// μ(I) flows near the free surface (viscosity ~ sqrt(h − z)), are polynomials in ξ, and functions
// smooth in z are even polynomials in s. See docs/numerics.md.
//
// Map::layer is the sqrt map stretched towards the surface: with t = 1 − ξ,
//   h − z = h S(t)²,  S(t) = β t + (1 − β) t⁵,  0 < β <= 1,
// an odd polynomial, so z is a polynomial of degree 10 in ξ, sqrt(h − z) = sqrt(h) S is one of degree 5,
// fields smooth in z are even in t, and Bagnold's (h − z)^{3/2} ∝ S³ is exact from degree 15: the
// base state's uniform-I start is the discrete solution, as with the sqrt map (β = 1). It is set by
// the layer thickness δ [d]: the depth of ξ = 1/2 below the surface, so that the upper half of the
// reference interval (half of the points) lies in 0 ≤ h − z ≤ δ; h/1024 < δ <= h/4 (h/4: the sqrt
// map). Near the surface h − z ≈ hβ²t², a sqrt map of the layer. See docs/numerics.md "Resolution
// that follows the surface layer" and layer_for() below.
#include <Eigen/Dense>

#include <string>

namespace stripes::column {

enum class Map { linear, sqrt_surface, layer };
Map parse_map(const std::string& name);  // "linear" | "sqrt" | "layer"; throws std::invalid_argument
std::string map_name(Map m);

// A map with its parameter: the layer thickness δ [d] of Map::layer (h/1024 < δ <= h/4, above; must
// be 0 for the other maps). It converts from and to a Map, so that Column(n, h, Map::sqrt_surface),
// map_name(c.map()) and c.map() == Map::linear read as before, and Column(n, h', c.map(), ...) copies
// a column's map with its layer thickness.
struct MapSpec {
  Map map;
  double layer;
  MapSpec(Map m, double layer_thickness = 0.0) : map(m), layer(layer_thickness) {}  // NOLINT: implicit on purpose
  operator Map() const { return map; }                                             // NOLINT: implicit on purpose
};

// β of Map::layer for a layer thickness δ in a column of depth h: sqrt(δ/h) = S(1/2) = β/2 + (1 − β)/32.
// Throws std::invalid_argument outside h/1024 < δ <= h/4.
double layer_beta(double layer, double depth);

// The layer thickness δ [d] of Map::layer for the stripe mode at cross-slope wavenumber k [1/d] in a
// column of depth h [d]: δ = sqrt(h/k)/3, clamped to [h/512, h/4] (h/4, the sqrt map, for
// k <= 16/(9h); k = 0 gives h/4). Measured basis (docs/numerics.md "Resolution that follows the
// surface layer"): model C, jop2006 glass beads, Φ = 0.65 − 0.3 I, μ_b = 0, h = 20, θ = 29.9°, k_x = 0:
// the stripe eigenvalue is within 1e-3 / 1e-4 (relative) from degree 23–31 / 24–36 at every
// k = 1, 3, 10, 30, 100, against 25 → 84 / 31 → 104 with the sqrt map. The best δ falls like k^{-1/2};
// the sqrt(h) is an assumption (h = 10, k = 30 checked: as good as 1.5/sqrt(k), the data do not
// separate them). Round-off in the eigenproblem limits σ to ~1e-5 relative at k >= 10 for every map,
// and with this δ it grows past n ≈ 48: use a degree near 40, not a ladder to 80+.
double layer_for(double k, double depth);

enum class Method { chebyshev, fd2, fd4 };
Method parse_method(const std::string& name);  // "chebyshev" | "fd2" | "fd4"; throws std::invalid_argument
std::string method_name(Method m);
int design_order(Method m);  // 2, 4; 0 for the spectral method

class Column {
 public:
  // degree: the polynomial degree (chebyshev) or the number of cells (fd2, fd4). map: a Map, or
  // {Map::layer, δ}. Throws std::invalid_argument for Map::layer without h/1024 < δ <= h/4.
  Column(int degree, double depth, MapSpec map, Method method = Method::chebyshev);

  int degree() const { return n_; }
  Method method() const { return method_; }
  int n_nodes() const { return n_ + 1; }
  int n_flux() const { return n_; }
  double depth() const { return h_; }
  MapSpec map() const { return {map_, layer_}; }  // the map and its layer thickness; converts to Map
  double layer() const { return layer_; }  // δ of Map::layer [d]; 0 for the other maps
  double beta() const { return beta_; }    // β of Map::layer (S ≈ βt at the surface); 1 for the others
  int base_node() const { return 0; }
  int surface_node() const { return n_; }

  const Eigen::VectorXd& z_nodes() const { return zn_; }
  const Eigen::VectorXd& z_flux() const { return zf_; }

  // Interpolation and d/dz between the two point sets (z-derivatives, metric included).
  const Eigen::MatrixXd& node_to_flux() const { return n2f_; }
  const Eigen::MatrixXd& node_to_flux_dz() const { return n2f_dz_; }
  const Eigen::MatrixXd& flux_to_node() const { return f2n_; }
  // At the surface node of the sqrt map dz/dξ = 0; that row holds the limit −f''(ξ=1)/(2h), exact for
  // fields even in s (smooth in z); for Map::layer −f''(ξ=1)/(2hβ²).
  const Eigen::MatrixXd& flux_to_node_dz() const { return f2n_dz_; }
  const Eigen::MatrixXd& node_dz() const { return n_dz_; }
  const Eigen::MatrixXd& flux_dz() const { return f_dz_; }  // d/dz of the flux polynomial, at flux points
  const Eigen::RowVectorXd& flux_to_surface() const { return f2s_; }
  const Eigen::RowVectorXd& flux_to_surface_dz() const { return f2s_dz_; }
  // The value at the top flux point predicted from the flux points below it (the polynomial of one
  // degree less, or the local stencil of fd2/fd4); its own entry is 0. Closes a field that has no
  // equation of its own at the point nearest the surface (model C's φ: docs/model.md §7).
  const Eigen::RowVectorXd& flux_top_from_below() const { return f_top_; }
  // ∫_0^h f dz for f given at the nodes (exact for the interpolating polynomial; for fd, of the local
  // interpolants).
  const Eigen::RowVectorXd& node_weights() const { return wn_; }

  // Interpolation of node / flux-point values to arbitrary heights (for output and plots).
  Eigen::MatrixXd node_interpolation(const Eigen::VectorXd& z) const;
  Eigen::MatrixXd flux_interpolation(const Eigen::VectorXd& z) const;

  double z_of(double xi) const;
  double xi_of(double z) const;
  double dz_dxi(double xi) const;

 private:
  int n_;
  double h_;
  Map map_;
  double layer_ = 0.0, beta_ = 1.0;
  Method method_;
  Eigen::VectorXd xin_, xif_, zn_, zf_;
  Eigen::MatrixXd n2f_, n2f_dz_, f2n_, f2n_dz_, n_dz_, f_dz_;
  Eigen::RowVectorXd f2s_, f2s_dz_, f_top_, wn_;
};

}  // namespace stripes::column
