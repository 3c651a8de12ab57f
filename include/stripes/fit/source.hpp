#pragma once
// One coarse-grained run as fitting data (docs/cg.md, "Fitting"): its complete time blocks, the
// cells kept by the exclusion rule, and per-cell standard errors of mu and phi from the spread of
// the block values. A bootstrap replicate draws the blocks with replacement, derives the fields
// from their summed raw sums and weighs by its own block errors.
#include <random>
#include <vector>

#include "stripes/fit/cells.hpp"
#include "stripes/fit/laws.hpp"

namespace stripes::fit {

class Source {
 public:
  // The complete blocks whose mid-time (block_t, one per block) lies in [t_from, t_to]; all complete
  // blocks when block_t is empty. Throws std::runtime_error with fewer than 3 of them.
  Source(const cg::Accumulator& a, double exclude_base, double exclude_top, const std::vector<double>& block_t = {},
         double t_from = 0, double t_to = 0);
  const std::vector<Cell>& cells() const { return cells_; }
  const std::vector<int>& selected() const { return keep_; }
  const std::vector<double>& mu_error() const { return mu_e_; }
  const std::vector<double>& phi_error() const { return phi_e_; }
  int blocks() const { return static_cast<int>(blocks_.size()); }
  // appends the observations (I, mu) and (I, phi) of the selected cells: of the whole average, or of
  // one bootstrap replicate
  void observe(Observations& mu, Observations& phi) const;
  void draw(std::mt19937_64& rng, Observations& mu, Observations& phi) const;

 private:
  void errors(const std::vector<std::size_t>& pick, std::vector<double>& me, std::vector<double>& pe) const;
  // The mean fields of the accumulator's blocks `blocks` (repeats count): their raw sums added, then derived.
  cg::Fields fields_of(const std::vector<int>& blocks) const;
  void append(const std::vector<Cell>& cs, const std::vector<double>& me, const std::vector<double>& pe,
              Observations& mu, Observations& phi) const;
  const cg::Accumulator* acc_;
  std::vector<int> blocks_, keep_;
  std::vector<Cell> cells_;
  std::vector<std::vector<Cell>> per_block_;
  std::vector<double> mu_e_, phi_e_;
};

}  // namespace stripes::fit
