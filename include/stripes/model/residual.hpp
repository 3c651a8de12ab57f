#pragma once
// The residual of the y–z equations on a column, and its linearization.
//
// One set of pointwise equations (pointwise.hpp, rheology/stress.hpp) gives both:
//  * the steady residual of an x–y-independent state, which the base-state solver drives to zero;
//  * the tangent about a base state for perturbations q̂ exp(i kx x + i ky y + σ t), in the form
//    (J + σ B) q̂ = 0, so that the stability problem is A q̂ = σ B q̂ with A = −J.
// At kx = ky = 0, J restricted to the steady unknowns is exactly the Jacobian of the steady
// residual: the base-state Newton solver uses it, and a test checks it against finite differences.
#include <Eigen/Dense>
#include <array>

#include "stripes/column/column.hpp"
#include "stripes/model/boundary.hpp"
#include "stripes/model/layout.hpp"
#include "stripes/model/physics.hpp"
#include "stripes/model/pointwise.hpp"

namespace stripes::model {

// The constant velocity a state's velocity slots are measured from: u = q_u + frame. A base state is
// kept in the frame of its surface (base::Result::q_rel): its velocity differs from the surface value
// like (h − z)^{3/2}, and derivatives of absolute values there cancel terms of the size of u_s, an
// error the eigenvalues at large k amplify (docs/numerics.md, "The base state in the frame of its
// surface"). Derivatives are taken of q_u, values (advection, the no-slip and kinematic rows) use u.
using Frame = std::array<double, 3>;

class ColumnModel {
 public:
  ColumnModel(Physics physics, column::Column column);
  const Physics& physics() const { return ph_; }
  const column::Column& column() const { return col_; }
  const Layout& layout() const { return lay_; }
  // The boundary conditions (boundary.hpp), and the rows they take from the interior equations.
  const std::vector<Boundary>& boundaries() const { return bcs_; }
  bool boundary_row(int row) const { return taken_[row]; }
  // Whether boundary conditions take every momentum row of a node (no momentum to evaluate there).
  bool momentum_taken(int node) const {
    return taken_[lay_.vel(0, node)] && taken_[lay_.vel(1, node)] && taken_[lay_.vel(2, node)];
  }

  // q: the steady unknowns (u, v, w at nodes; s at flux points). Throws std::domain_error where the
  // state leaves the laws' domain (γ̇ <= 0 or p <= 0 at a flux point).
  Eigen::VectorXd steady_residual(const Eigen::VectorXd& q, const Frame& frame = {}) const;

  // Volume fraction at the nodes / flux points of a steady state.
  Eigen::VectorXd phi_nodes(const Eigen::VectorXd& q) const;
  Eigen::VectorXd phi_flux(const Eigen::VectorXd& q) const;
  // Pressure and inertial number at the flux points (for output).
  Eigen::VectorXd pressure_flux(const Eigen::VectorXd& q, const Frame& frame = {}) const;
  Eigen::VectorXd inertial_number_flux(const Eigen::VectorXd& q, const Frame& frame = {}) const;
  // The frame of q's surface node, and q moved into it (velocity slots minus the surface velocity).
  Frame surface_frame(Eigen::VectorXd& q) const;
  // q (in `frame`) as absolute velocities.
  Eigen::VectorXd absolute(Eigen::VectorXd q, const Frame& frame) const;

 private:
  Physics ph_;
  column::Column col_;
  Layout lay_;
  std::vector<Boundary> bcs_;
  std::vector<bool> taken_;  // per equation row
};

class Tangent {
 public:
  Tangent(const ColumnModel& model, const Eigen::VectorXd& q0, const Frame& frame = {});
  // J and B of size layout().size() (with η and the kinematic row).
  void assemble(double kx, double ky, Eigen::MatrixXcd& J, Eigen::MatrixXcd& B) const;
  const ColumnModel& model() const { return model_; }
  // δσ_ab (a, b = x, y, z; index 3a + b) at the flux points as rows over all unknowns.
  std::vector<Eigen::MatrixXcd> stress_rows(double kx, double ky) const;

 private:
  const ColumnModel& model_;
  // Pointwise tangents, columns as in the *Slots of pointwise.hpp: stress at flux points (9 rows,
  // 3a + b), momentum at nodes, mass at flux points, and each boundary condition of the model's
  // (model.boundaries(), in that order).
  std::vector<Eigen::Matrix<double, 9, StressSlots::count>> Js_;
  std::vector<Eigen::Matrix<double, 3, MomentumSlots::count>> Jm_;
  std::vector<Eigen::Matrix<double, 1, MassSlots::count>> Jc_;
  std::vector<Eigen::MatrixXd> Jb_;
};

}  // namespace stripes::model
