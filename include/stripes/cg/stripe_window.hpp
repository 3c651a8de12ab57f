#pragma once
// What `dem stripes` reports of a run beside its modes: the flow over the fit window (from the
// run's /series) and a few whole y-z fields of the coarse-grained blocks (docs/stripes_dem.md).
#include <string>
#include <vector>

#include "stripes/cg/fields.hpp"

namespace stripes::cg {

// The mean velocity and overlap of the sampled series over the fit window [t0, t1] widened by half a
// block each side: the flow state (flow_state, tolerance tol), its relative change, the first and
// last u_x inside, the largest overlap up to the window's end and in the whole run.
struct WindowFlow {
  std::string state;
  double velocity_change = 0, u_first = 0, u_last = 0, max_overlap = 0, max_overlap_run = 0;
};
WindowFlow window_flow(const std::vector<double>& t, const std::vector<double>& ux, const std::vector<double>& overlap,
                       double t0, double t1, double half_block, double tol);

// Every `every`-th block (the every-th, the 2 every-th, ...): its mid-time, and phi and u_x per cell
// (u_x = 0 where phi = 0).
struct YzFields {
  std::vector<double> t, phi, u;
};
YzFields yz_fields(const Accumulator& a, const std::vector<double>& block_t, long every);

}  // namespace stripes::cg
