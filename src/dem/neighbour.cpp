// Neighbour list: a Verlet half list with skin on linked cells of side >= d + skin, rebuilt when it
// may miss a contact (System::list_valid: two sufficient tests, derived in docs/dem.md).
//
// At every build the arrays are sorted by cell (z-major, then y, then x; a stable counting sort).
// A cell's grains are then contiguous, the three x-adjacent cells of a row are one contiguous
// range, and a grain's partners lie nearby in memory: the half stencil (the rest of the own cell
// and the 13 cells ahead) is scanned as at most 5 ranges (a few more across the periodic seam),
// each with one image shift; a partner has a higher index except across the periodic seams of a
// layer (the next cell in x or row in y wraps to the start of the layer). The springs follow
// their pair through the re-ordering: the old list is kept under the old indices and looked up
// through the permutation.
#include <omp.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#include "detail.hpp"
#include "stripes/dem/system.hpp"

namespace stripes::dem {

using detail::kParallelMin;

namespace {

inline double wrap(double a, double l) {
  a = std::fmod(a, l);
  if (a < 0) a += l;
  if (a >= l) a = 0;
  return a;
}


}  // namespace

int System::threads() const { return x_.size() > kParallelMin ? omp_get_max_threads() : 1; }

// Thread t's grains: its range of the force split when that is current (so a grain's data are
// written by the core that uses them: on this machine a cache line fetched from the other core
// costs more than the arithmetic on it), an even split otherwise.
std::pair<std::size_t, std::size_t> System::own_range(int t, int nt) const {
  const std::size_t n = x_.size();
  if (split_.size() == static_cast<std::size_t>(nt) + 1 && split_[nt] == n) return {split_[t], split_[t + 1]};
  return {n * t / nt, n * (t + 1) / nt};
}

void System::bin(const std::vector<V3>& pos) {
  const std::size_t n = pos.size();
  const double rc = 1.0 + np_.skin;
  Cells& g = cells_;
  g.nx = std::max(1, static_cast<int>(box_.lx / rc));
  g.ny = std::max(1, static_cast<int>(box_.ly / rc));
  g.cx = box_.lx / g.nx;
  g.cy = box_.ly / g.ny;
  double zlo = n ? pos[0].z : 0, zhi = zlo;
  for (std::size_t i = 0; i < n; ++i) zlo = std::min(zlo, pos[i].z), zhi = std::max(zhi, pos[i].z);
  g.z0 = zlo;
  g.cz = rc;
  g.nz = std::clamp(static_cast<int>((zhi - zlo) / rc) + 1, 1, 4096);
  const int ncell = g.nx * g.ny * g.nz;
  cell_.resize(n);
  std::int32_t* C = cell_.data();
  const V3* X = pos.data();
  const int nt = threads();
#pragma omp parallel num_threads(nt)
  {
    const auto [i0, i1] = own_range(omp_get_thread_num(), nt);
    for (std::size_t i = i0; i < i1; ++i) {
      const int ix = std::clamp(static_cast<int>(X[i].x / g.cx), 0, g.nx - 1);
      const int iy = std::clamp(static_cast<int>(X[i].y / g.cy), 0, g.ny - 1);
      const int iz = std::clamp(static_cast<int>((X[i].z - g.z0) / g.cz), 0, g.nz - 1);
      C[i] = (iz * g.ny + iy) * g.nx + ix;
    }
  }
  cstart_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cstart_[C[i] + 1];
  for (int k = 0; k < ncell; ++k) cstart_[k + 1] += cstart_[k];
  perm_.resize(n);
  std::vector<std::int32_t>& fill = ws_fill_;
  fill.assign(cstart_.begin(), cstart_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) perm_[fill[C[i]]++] = static_cast<std::int32_t>(i);
}

void System::rebuild() {
  const std::size_t n = x_.size();
  const int nt = threads();
#pragma omp parallel num_threads(nt)
  {
    const auto [i0, i1] = own_range(omp_get_thread_num(), nt);
    for (std::size_t i = i0; i < i1; ++i) x_[i].x = wrap(x_[i].x, box_.lx), x_[i].y = wrap(x_[i].y, box_.ly);
  }
  bin(x_);
  // the old list stays indexed by the old order until the springs are handed over
  old_start_.swap(start_);
  old_pairs_.swap(pairs_);
  old_shear_.swap(shear_);
  // a[new] = a[old = perm[new]] for every per-grain array, each thread writing the range it will
  // own (that of the last split: the new one differs by a few grains)
  Scratch& sc = ws_;
  sc.x.resize(n), sc.v.resize(n), sc.w.resize(n), sc.f.resize(n), sc.t.resize(n), sc.tag.resize(n), sc.fr.resize(n);
  xref_.resize(n);
  const std::int32_t* P = perm_.data();
#pragma omp parallel num_threads(nt)
  {
    const auto [i0, i1] = own_range(omp_get_thread_num(), nt);
    for (std::size_t k = i0; k < i1; ++k) {
      const std::int32_t o = P[k];
      sc.x[k] = x_[o], xref_[k] = x_[o], sc.v[k] = v_[o], sc.w[k] = w_[o], sc.f[k] = f_[o], sc.t[k] = t_[o];
      sc.tag[k] = tag_[o], sc.fr[k] = frozen_[o];
    }
  }
  x_.swap(sc.x), v_.swap(sc.v), w_.swap(sc.w), f_.swap(sc.f), t_.swap(sc.t), tag_.swap(sc.tag), frozen_.swap(sc.fr);
  build_list();
  hand_over_springs();
  set_stream();
  build_step_ = step_;
  stream_jump_ = detail::max_jump(stream_);
  ++rebuilds_;
}

// The mean (x, y) velocity of the flowing grains of each cell layer (the arrays are in cell order:
// a layer is a contiguous range), summed serially in array order. Layers below the lowest one with
// flowing grains have 0 (the base does not move), empty layers above it repeat the layer below.
// Any choice is valid for the rebuild test; a good one (the local mean flow) keeps the list longest,
// and small jumps between layers matter as much as the fit within a layer.
void System::set_stream() {
  const Cells& g = cells_;
  const std::size_t layer = static_cast<std::size_t>(g.nx) * g.ny;
  stream_.assign(g.nz, V3{});
  bool seen = false;
  for (int b = 0; b < g.nz; ++b) {
    double sx = 0, sy = 0;
    long cnt = 0;
    for (std::int32_t i = cstart_[b * layer]; i < cstart_[(b + 1) * layer]; ++i)
      if (!frozen_[i]) sx += v_[i].x, sy += v_[i].y, ++cnt;
    if (cnt > 0) stream_[b] = {sx / cnt, sy / cnt, 0.0}, seen = true;
    else if (seen) stream_[b] = stream_[b - 1];
  }
}

double detail::max_jump(const std::vector<V3>& u) {
  double j = 0;
  for (std::size_t b = 0; b + 1 < u.size(); ++b) {
    const double dx = u[b + 1].x - u[b].x, dy = u[b + 1].y - u[b].y;
    j = std::max(j, std::sqrt(dx * dx + dy * dy));  // IEEE operations only: the same bits with any libm
  }
  return j;
}

void System::build_list() {
  const std::size_t n = xref_.size();
  const double rc = 1.0 + np_.skin, rc2 = rc * rc;
  const Cells g = cells_;
  const std::int32_t* CS = cstart_.data();
  const V3* X = xref_.data();
  const std::uint8_t* FR = frozen_.data();
  const double lx = box_.lx, ly = box_.ly;
  start_.resize(n + 1);  // each thread writes its own range
  work_.resize(n);
  std::size_t maxcell = 1;
  for (int k = 0; k < g.nx * g.ny * g.nz; ++k) maxcell = std::max<std::size_t>(maxcell, CS[k + 1] - CS[k]);
  const std::size_t room = 14 * maxcell;  // candidates of one grain, at most
  // One pass into per-thread buffers over contiguous ranges of i, concatenated in order: the list is
  // the same whatever the thread count.
  const int nt = threads();
  if (static_cast<int>(ws_buf_.size()) < nt) ws_buf_.resize(nt);
  std::vector<std::size_t> counts(nt, 0), offset(nt, 0);
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num(), tn = omp_get_num_threads();
    const auto [i0, i1] = own_range(t, tn);
    std::vector<Pair>& out = ws_buf_[t];
    if (out.size() < (i1 - i0) * 8 + room) out.resize((i1 - i0) * 8 + room);
    std::size_t pos = 0;
    // the cell of grain i0
    int c = static_cast<int>(std::upper_bound(CS, CS + g.nx * g.ny * g.nz + 1, static_cast<std::int32_t>(i0)) - CS) - 1;
    for (std::size_t i = i0; i < i1; ++i) {
      while (static_cast<std::int32_t>(i) >= CS[c + 1]) ++c;
      if (out.size() < pos + room) out.resize(2 * out.size() + room);
      Pair* o = out.data();
      const V3 xi = X[i];
      const bool fi = FR[i];
      const std::int32_t ii = static_cast<std::int32_t>(i);
      const std::size_t before = pos;
      std::int32_t touching = 0;
      // Branch-free append (whether a candidate is kept is unpredictable): every candidate is
      // written at the end, which only a kept one advances.
      auto scan = [&](std::int32_t a, std::int32_t b, double sx, double sy) {
        for (std::int32_t q = a; q < b; ++q) {
          const double dx = xi.x - (X[q].x + sx), dy = xi.y - (X[q].y + sy), dz = xi.z - X[q].z;
          const double r2 = dx * dx + dy * dy + dz * dz;
          const bool keep = (r2 < rc2) & !(fi & (FR[q] != 0));
          o[pos] = {ii, q};
          pos += keep;
          touching += keep & (r2 < 1.0);
        }
      };
      const int ix = c % g.nx, iy = (c / g.nx) % g.ny, iz = c / (g.nx * g.ny);
      // the three cells ix-1..ix+1 of row (jy, jz): one range, or two across the seam in x
      auto row = [&](int jy, int jz) {
        double sy = 0;
        if (jy < 0) jy += g.ny, sy = -ly;
        else if (jy >= g.ny) jy -= g.ny, sy = ly;
        const int r = (jz * g.ny + jy) * g.nx;
        if (ix == 0) {
          scan(CS[r], CS[r + 2], 0.0, sy);
          scan(CS[r + g.nx - 1], CS[r + g.nx], -lx, sy);
        } else if (ix == g.nx - 1) {
          scan(CS[r + g.nx - 2], CS[r + g.nx], 0.0, sy);
          scan(CS[r], CS[r + 1], lx, sy);
        } else {
          scan(CS[r + ix - 1], CS[r + ix + 2], 0.0, sy);
        }
      };
      // own row: the rest of the own cell and the next cell in x
      const int r0 = (iz * g.ny + iy) * g.nx;
      if (ix + 1 < g.nx) {
        scan(ii + 1, CS[r0 + ix + 2], 0.0, 0.0);
      } else {
        scan(ii + 1, CS[r0 + ix + 1], 0.0, 0.0);
        scan(CS[r0], CS[r0 + 1], lx, 0.0);
      }
      row(iy + 1, iz);
      if (iz + 1 < g.nz) row(iy - 1, iz + 1), row(iy, iz + 1), row(iy + 1, iz + 1);
      start_[i + 1] = static_cast<std::int32_t>(pos - before);
      // work estimate for the force split: a listed pair, plus as much again for one in contact
      // (measured: the contact law and the scatter cost about what the distance test of a pair does)
      work_[i] = static_cast<double>(pos - before) + touching;
    }
    counts[t] = pos;
#pragma omp barrier
#pragma omp single
    {
      std::size_t total = 0;
      for (int u = 0; u < tn; ++u) offset[u] = total, total += counts[u];
      pairs_.resize(total);
      shear_.resize(total);
      touch_.resize(total);
      if (keep_pair_forces_) pf_.resize(total);
    }
    // each thread places its pairs and turns its counts into list offsets
    std::copy(out.begin(), out.begin() + pos, pairs_.begin() + offset[t]);
    std::int32_t acc = static_cast<std::int32_t>(offset[t]);
    for (std::size_t i = i0; i < i1; ++i) acc += start_[i + 1], start_[i + 1] = acc;
    if (keep_pair_forces_) std::fill(pf_.begin() + offset[t], pf_.begin() + offset[t] + pos, V3{});
  }
  start_[0] = 0;
  work_sum_.resize(n + 1);
  work_sum_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) work_sum_[i + 1] = work_sum_[i] + work_[i];
  react_lo_.assign(n, INT32_MAX);
  react_hi_.assign(n, -1);
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const Pair p = pairs_[k];
    react_lo_[p.j] = std::min(react_lo_[p.j], p.i);
    react_hi_[p.j] = std::max(react_hi_[p.j], p.i);
  }
  set_split(threads());
}

void System::hand_over_springs() {
  const std::size_t n = x_.size();
  V3* SH = shear_.data();
  std::uint8_t* TO = touch_.data();
  if (old_start_.size() != n + 1) {  // first build (or grains added): no history
    std::fill(shear_.begin(), shear_.end(), V3{});
    std::fill(touch_.begin(), touch_.end(), 0);
    return;
  }
  // New pair (i, j) is old pair (perm i, perm j): its spring is in the old list of perm i, or, with
  // the opposite orientation, in that of perm j. Read-only lookups, in parallel.
  const std::int32_t* OS = old_start_.data();
  const Pair* OP = old_pairs_.data();
  const V3* OH = old_shear_.data();
  const std::int32_t* S = start_.data();
  const Pair* P = pairs_.data();
  const std::int32_t* PM = perm_.data();
  const int nt = threads();
#pragma omp parallel num_threads(nt)
  {
    const auto [i0, i1] = own_range(omp_get_thread_num(), nt);
    for (std::size_t i = i0; i < i1; ++i) {
      const std::int32_t oi = PM[i];
      for (std::int32_t k = S[i]; k < S[i + 1]; ++k) {
        const std::int32_t oj = PM[P[k].j];
        V3 sh{};
        bool found = false;
        for (std::int32_t q = OS[oi]; q < OS[oi + 1]; ++q)
          if (OP[q].j == oj) {
            sh = OH[q], found = true;
            break;
          }
        if (!found)
          for (std::int32_t q = OS[oj]; q < OS[oj + 1]; ++q)
            if (OP[q].j == oi) {
              sh = {-OH[q].x, -OH[q].y, -OH[q].z};
              break;
            }
        SH[k] = sh;
        TO[k] = (sh.x != 0.0 || sh.y != 0.0 || sh.z != 0.0) ? 1 : 0;
      }
    }
  }
}

// Ranges of grains with the shares share_ of the estimated work (dense bottom, dilute top; equal
// shares to begin with). The split does not enter the bits (forces.cpp), so it may change at any step.
void System::set_split(int nt) {
  const std::size_t n = x_.size();
  if (share_.size() != static_cast<std::size_t>(nt)) share_.assign(nt, 1.0 / nt);
  split_.assign(nt + 1, 0);
  split_[nt] = n;
  double acc = 0;
  for (int u = 1; u < nt; ++u) {
    acc += share_[u - 1];
    const double target = acc * work_sum_[n];
    split_[u] = static_cast<std::size_t>(std::lower_bound(work_sum_.begin(), work_sum_.end(), target) - work_sum_.begin());
    split_[u] = std::clamp(split_[u], split_[u - 1], n);
  }
}

// Dynamic balance: the core that was slower at the last force evaluation gets less work at the next.
// The target shares would have equalised the measured busy times (seconds per unit of estimated
// work, per thread); the shares move a tenth of the way there, at most 1% of the work per step, so
// that a stray interruption of one step does not throw the split about. A virtual core that slows
// down for a while thus hands work to the other one instead of keeping it waiting at every barrier.
void System::balance(int nt) {
  static const bool off = std::getenv("STRIPES_DEM_STATIC_SPLIT") != nullptr;
  if (off || busy_.size() != static_cast<std::size_t>(nt) || share_.size() != static_cast<std::size_t>(nt) ||
      split_.size() != static_cast<std::size_t>(nt) + 1 || work_sum_.size() != x_.size() + 1)
    return;
  std::vector<double> speed(nt);
  double total = 0;
  for (int t = 0; t < nt; ++t) {
    const double w = work_sum_[split_[t + 1]] - work_sum_[split_[t]];
    if (!(w > 0) || !(busy_[t] > 0)) return;
    speed[t] = w / busy_[t];
    total += speed[t];
  }
  for (int t = 0; t < nt; ++t) share_[t] += std::clamp(0.1 * (speed[t] / total - share_[t]), -0.01, 0.01);
  double s = 0;
  for (double x : share_) s += x;
  for (double& x : share_) x /= s;
  set_split(nt);
}

}  // namespace stripes::dem
