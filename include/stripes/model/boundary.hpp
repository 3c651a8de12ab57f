#pragma once
// The boundary conditions of the column, declared once (docs/model.md §4.3). Each entry says which
// law holds at which point; the law names the pointwise function it evaluates (pointwise.hpp) and
// the equation rows it takes over. ColumnModel::steady_residual evaluates the entries with doubles,
// Tangent differentiates the same evaluation with dual numbers and assembles J and B from it, so the
// two cannot disagree about where a boundary is or what holds there.
//
// A problem with more boundaries (side walls of a 2-D cross-section) adds entries, and a law where
// a wall needs one; the interior equations hold wherever no entry takes a row.
#include <Eigen/Dense>
#include <complex>
#include <variant>
#include <vector>

#include "stripes/column/column.hpp"
#include "stripes/model/layout.hpp"
#include "stripes/model/physics.hpp"

namespace stripes::model {

// u = 0 at a node (no_slip_residual): the three velocity rows there.
struct NoSlip {
  int node;
};
// σ n = 0 on the deflected surface above a node (surface_traction_residual): its velocity rows.
struct Traction {
  int node;
};
// The surface moves with the grains of a node (kinematic_residual): the η row, which a steady
// state (flat surface) does not have.
struct Kinematic {
  int node;
};
// Model C's φ at a flux point continues the field below (top_closure_residual): its mass row.
struct TopClosure {
  int flux;
};

using Boundary = std::variant<NoSlip, Traction, Kinematic, TopClosure>;

// No slip at the base; traction and the kinematic condition at the surface; model C's top closure.
std::vector<Boundary> column_boundaries(const Physics& ph, const column::Column& col);

// The equation rows b takes over (of the full problem, with η).
std::vector<int> boundary_rows(const Boundary& b, const Layout& L);

// What the laws read of a steady state: velocity (absolute) at the nodes, σ_ab (column 3a + b) and
// the scalar at the flux points.
struct BoundaryState {
  const column::Column& col;
  const Eigen::MatrixXd& u_n;
  const Eigen::MatrixXd& sigma;
  const Eigen::VectorXd& s;
};

// b's rows of the steady residual (none for the kinematic condition).
void steady_boundary_rows(const Boundary& b, const BoundaryState& q, const Layout& L, Eigen::VectorXd& R);

// b's pointwise tangent: one row per equation row, columns as in its *Slots of pointwise.hpp.
Eigen::MatrixXd boundary_tangent(const Boundary& b, const BoundaryState& q);

// What the slots mean for a perturbation ~ exp(i kx x + i ky y): δσ_ab at the flux points as rows
// over the unknowns (Tangent::stress_rows), the column's operators, and the symbols of ∂x, ∂y.
struct BoundarySymbols {
  const Layout& L;
  const column::Column& col;
  const std::vector<Eigen::MatrixXcd>& sigma;
  std::complex<double> ik[2];
};

// b's rows of J and B from its pointwise tangent.
void assemble_boundary(const Boundary& b, const Eigen::MatrixXd& tangent, const BoundarySymbols& y,
                       Eigen::MatrixXcd& J, Eigen::MatrixXcd& B);

}  // namespace stripes::model
