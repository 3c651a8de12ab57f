#pragma once
// The raw sums of one cell as typed fields (as MercuryDPM's CG fields): each field type owns its
// slots in the stored row of raw::count numbers, and CellSums derives the continuum fields from
// them (docs/cg.md gives the formulas). Only the producer (Accumulator::add) and the file layout
// see the slots; every consumer asks CellSums for a named field, so the layout can change in one
// place.
#include <array>
#include <cstddef>
#include <vector>

namespace stripes::cg {

namespace raw {
// A field's slots: `size` numbers from `offset` on
template <int Offset, int Size>
struct Slots {
  static constexpr int offset = Offset, size = Size;
};
// rho = sum m psi
struct Density : Slots<0, 1> {};
// p_a = sum m v_a psi
struct Momentum : Slots<1, 3> {};
// M_ab = sum m v_a v_b psi, symmetric: xx yy zz xy xz yz
struct MomentumFlux : Slots<4, 6> {
  static constexpr int slot(int a, int b) {
    constexpr int sym[3][3] = {{0, 3, 4}, {3, 1, 5}, {4, 5, 2}};
    return sym[a][b];
  }
};
// C_ab = -sum f_a r_b int psi ds (row-major; not symmetric with tangential forces)
struct ContactStress : Slots<10, 9> {};
// L_a = sum m w_a psi
struct AngularMomentum : Slots<19, 3> {};
// W = sum m cdf_z(z_i - z) psi_y: the mass above the node without a quadrature error
struct MassAbove : Slots<22, 1> {};
inline constexpr int count = MassAbove::offset + MassAbove::size;
static_assert(count == 23, "files written before hold 23 numbers per cell (docs/cg.md, Output)");
// The slot of component i of field F in a cell's row.
template <class F>
constexpr int slot(int i = 0) {
  return F::offset + i;
}
}  // namespace raw

// One cell's raw sums over `samples` samples and the fields derived from their time means.
class CellSums {
 public:
  // How a time mean is taken. cg::derive multiplies by 1/n, the stripe profiles divide by n; the two
  // differ in the last bit, and both are kept so that no output changed when the fields got types.
  enum class Mean { reciprocal, quotient };
  CellSums(const std::vector<double>& sums, int cell, long samples, Mean m = Mean::reciprocal)
      : s_(sums.data() + static_cast<std::size_t>(cell) * raw::count),
        n_(static_cast<double>(samples)),
        inv_(1.0 / n_),
        quotient_(m == Mean::quotient) {}

  // phi = <rho> (rho_s = 1)
  double density() const { return mean(raw::slot<raw::Density>()); }
  double momentum(int a) const { return mean(raw::slot<raw::Momentum>(a)); }
  // u = <p>/<rho> (0 where no mass)
  std::array<double, 3> velocity() const { return per_mass<raw::Momentum>(); }
  // <L>/<rho>
  std::array<double, 3> spin() const { return per_mass<raw::AngularMomentum>(); }
  // -(<M> - <rho> u u): the fluctuation about the time-mean velocity at the node (row-major, symmetric)
  std::array<double, 9> kinetic_stress() const {
    std::array<double, 9> k{};
    const double rho = density();
    if (!(rho > 0)) return k;
    const std::array<double, 3> u = velocity();
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        k[3 * a + b] = -(mean(raw::slot<raw::MomentumFlux>(raw::MomentumFlux::slot(a, b))) - rho * u[a] * u[b]);
    return k;
  }
  // <C> (row-major)
  std::array<double, 9> contact_stress() const {
    std::array<double, 9> c;
    for (int q = 0; q < 9; ++q) c[q] = mean(raw::slot<raw::ContactStress>(q));
    return c;
  }
  // -tr(kinetic stress) / (3 rho)
  double temperature(const std::array<double, 9>& kinetic) const {
    const double rho = density();
    double tr = 0;  // from +0, as before: a trace of -0 gives +0
    for (int a = 0; a < 3; ++a) tr += kinetic[4 * a];
    return rho > 0 ? -tr / (3 * rho) : 0.0;
  }
  // <W>: the integral of rho from the node up
  double mass_above() const { return mean(raw::slot<raw::MassAbove>()); }

 private:
  double mean(int q) const { return quotient_ ? s_[q] / n_ : s_[q] * inv_; }
  template <class F>
  std::array<double, 3> per_mass() const {
    std::array<double, 3> v{};
    const double rho = density();
    if (rho > 0)
      for (int a = 0; a < 3; ++a) v[a] = mean(raw::slot<F>(a)) / rho;
    return v;
  }
  const double* s_;
  double n_, inv_;
  bool quotient_;
};

}  // namespace stripes::cg
