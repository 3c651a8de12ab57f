#pragma once
// Where in depth an eigenfunction lives: a short-wave mode confined to a few d below the free
// surface (where P -> 0 and the laws degenerate) against a long-wave mode that fills the depth
// (docs/onset.md, "Where a mode lives").
#include <Eigen/Dense>

#include <cmath>

#include "stripes/model/residual.hpp"

namespace stripes::stability {

// For a field f(z) on 0 <= z <= h, with ζ = h − z the depth below the free surface:
struct Location {
  double centroid = NAN;      // ∫ ζ |f|² dz / ∫ |f|² dz [d]
  double top_fraction = NAN;  // ∫_{ζ < δ} |f|² dz / ∫ |f|² dz
  double norm = 0;            // ∫ |f|² dz (of the eigenvector as normalised)
};

// Of the velocity |u'|² + |v'|² + |w'|² (at the nodes) and of the scalar field (φ' in model C, p'
// in N and I; at the flux points, extrapolated to the ends), for an eigenvector q in the layout of
// `m`, with δ = surface_depth [d]. Integrated on `samples` points uniform in z (the polynomials
// interpolated), so that the partial integral over ζ < δ needs no quadrature of its own.
struct ModeLocation {
  Location velocity, scalar;
};
ModeLocation locate(const model::ColumnModel& m, const Eigen::VectorXcd& q, double surface_depth, int samples = 801);

// The same two numbers for |f|² sampled at heights z (ascending, 0 .. h), by the trapezoidal rule.
Location locate_samples(const Eigen::VectorXd& z, const Eigen::VectorXd& f2, double depth, double surface_depth);

}  // namespace stripes::stability
