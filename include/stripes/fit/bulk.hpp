#pragma once
// The bulk of a coarse-grained run per time block: the means of I, μ and φ over the cells the
// fit keeps (select_cells: valid, `exclude_base` above the base and `exclude_top` below the surface
// of that block), as the series the flow-state rule tests for trends (cg::classify_flow).
#include <vector>

#include "stripes/cg/fields.hpp"
#include "stripes/cg/stripes.hpp"

namespace stripes::fit {

// One value per complete block (block_t: the blocks' mid-times, cg::block_mid_times); a block with no
// kept cell is skipped. Series named "I", "mu", "phi" (μ = τ:D′/(p γ̇), docs/conventions.md).
std::vector<cg::BulkSeries> bulk_series(const cg::Accumulator& a, const std::vector<double>& block_t, double exclude_base,
                                        double exclude_top);

}  // namespace stripes::fit
