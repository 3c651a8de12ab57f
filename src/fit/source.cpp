#include "stripes/fit/source.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "stripes/fit/draw.hpp"

namespace stripes::fit {

Source::Source(const cg::Accumulator& a, double exclude_base, double exclude_top, const std::vector<double>& block_t,
               double t_from, double t_to)
    : acc_(&a) {
  const cg::Grid& g = a.grid();
  const bool window = !block_t.empty();
  if (window && block_t.size() != a.block_sums().size()) throw std::invalid_argument("Source: one time per block expected");
  for (std::size_t b = 0; b < a.block_sums().size(); ++b)  // the last block may be partial
    if (a.block_samples()[b] == a.block() && (!window || (block_t[b] >= t_from && block_t[b] <= t_to)))
      blocks_.push_back(static_cast<int>(b));
  if (blocks_.size() < 3)
    throw std::runtime_error(std::string("fewer than 3 complete time blocks") + (window ? " in the time window" : "") +
                             ": average longer or shorten -cg_block_dt");
  // Without a window the mean fields are the whole run's, the partial last block included (as before
  // windows existed); with one, those of its blocks.
  const cg::Fields all = window ? fields_of(blocks_) : cg::derive(a.sum(), a.samples(), g.cells());
  cells_ = cells_of(all, g);
  keep_ = select_cells(cells_, all, g, exclude_base, exclude_top);
  for (int b : blocks_) per_block_.push_back(cells_of(cg::derive(a.block_sums()[b], a.block_samples()[b], g.cells()), g));
  std::vector<std::size_t> every(blocks_.size());
  for (std::size_t b = 0; b < every.size(); ++b) every[b] = b;
  errors(every, mu_e_, phi_e_);
}

void Source::errors(const std::vector<std::size_t>& pick, std::vector<double>& me, std::vector<double>& pe) const {
  const std::size_t nc = cells_.size();
  const double n = static_cast<double>(pick.size());
  me.assign(nc, 0.0), pe.assign(nc, 0.0);
  for (std::size_t c = 0; c < nc; ++c) {
    double mm = 0, pm = 0;
    for (std::size_t b : pick) mm += per_block_[b][c].mu / n, pm += per_block_[b][c].phi / n;
    for (std::size_t b : pick)
      me[c] += std::pow(per_block_[b][c].mu - mm, 2), pe[c] += std::pow(per_block_[b][c].phi - pm, 2);
    me[c] = std::sqrt(me[c] / (n * (n - 1.0))), pe[c] = std::sqrt(pe[c] / (n * (n - 1.0)));
  }
}

void Source::append(const std::vector<Cell>& cs, const std::vector<double>& me, const std::vector<double>& pe,
                    Observations& mu, Observations& phi) const {
  for (int c : keep_) {
    if (!cs[c].valid || !(cs[c].I > 0)) continue;
    if (me[c] > 0) mu.I.push_back(cs[c].I), mu.y.push_back(cs[c].mu), mu.e.push_back(me[c]);
    if (pe[c] > 0) phi.I.push_back(cs[c].I), phi.y.push_back(cs[c].phi), phi.e.push_back(pe[c]);
  }
}

void Source::observe(Observations& mu, Observations& phi) const { append(cells_, mu_e_, phi_e_, mu, phi); }

cg::Fields Source::fields_of(const std::vector<int>& blocks) const {
  std::vector<double> sum(acc_->sum().size(), 0.0);
  long n = 0;
  for (int b : blocks) {
    const std::vector<double>& s = acc_->block_sums()[b];
    for (std::size_t q = 0; q < sum.size(); ++q) sum[q] += s[q];
    n += acc_->block_samples()[b];
  }
  return cg::derive(sum, n, acc_->grid().cells());
}

void Source::draw(std::mt19937_64& rng, Observations& mu, Observations& phi) const {
  const std::size_t nb = blocks_.size();
  std::vector<std::size_t> pick(nb);
  std::vector<int> drawn(nb);
  for (std::size_t i = 0; i < nb; ++i) {
    pick[i] = static_cast<std::size_t>(uniform_below(rng, nb));
    drawn[i] = blocks_[pick[i]];
  }
  std::vector<double> me, pe;
  errors(pick, me, pe);
  append(cells_of(fields_of(drawn), acc_->grid()), me, pe, mu, phi);
}

}  // namespace stripes::fit
