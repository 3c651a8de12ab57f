#include "stripes/dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "detail.hpp"

namespace stripes::dem {

using namespace detail;

Derived derive(const ContactParams& p) {
  if (!(p.kn > 0) || !(p.e > 0 && p.e <= 1) || !(p.kt_ratio >= 0) || !(p.mu >= 0) || !(p.gamma_t >= 0) ||
      !(p.dt_fraction > 0 && p.dt_fraction <= 0.2))
    throw std::invalid_argument("dem: contact parameters out of range");
  Derived d{};
  d.kn = p.kn;
  d.kt = p.kt_ratio * p.kn;
  d.mu = p.mu;
  d.gamma_t = p.gamma_t;
  const double m_pp = kMass / 2.0;
  const double le = std::log(p.e);
  // m x'' + m gamma_n x' + k x = 0 (per unit effective mass): t_c = pi / omega,
  // omega^2 = k/m - gamma_n^2/4, e = exp(-gamma_n t_c / 2).
  d.tc = std::sqrt((kPi * kPi + le * le) * m_pp / p.kn);
  d.gamma_n = -2.0 * le / d.tc;
  d.dt = p.dt_fraction * d.tc;
  // A grain on a frozen base grain: m_eff = m, same gamma_n (a rate).
  const double om2 = p.kn / kMass - 0.25 * d.gamma_n * d.gamma_n;
  d.tc_base = kPi / std::sqrt(om2);
  d.e_base = std::exp(-0.5 * d.gamma_n * d.tc_base);
  return d;
}

System::System(const ContactParams& cp, const Box& box, const NeighbourParams& np)
    : cp_(cp), d_(derive(cp)), box_(box), np_(np) {
  const double rc = 1.0 + np.skin;
  if (!(np.skin > 0 && np.skin < 1)) throw std::invalid_argument("dem: skin must lie in (0, 1) d");
  if (!(box.lx >= 3 * rc && box.ly >= 3 * rc))
    throw std::invalid_argument("dem: the periodic box must be at least 3 (d + skin) long in x and y");
}

void System::set_theta(double theta_deg) {
  const double th = theta_deg * kPi / 180.0;
  grav_ = {std::sin(th), 0.0, -std::cos(th)};
}

void System::add(V3 x, V3 v, bool frozen, V3 w) {
  tag_.push_back(static_cast<std::int64_t>(x_.size()));
  x_.push_back(x);
  v_.push_back(frozen ? V3{} : v);
  w_.push_back(frozen ? V3{} : w);
  f_.push_back({});
  t_.push_back({});
  xref_.push_back(x);
  frozen_.push_back(frozen ? 1 : 0);
  ready_ = false;
}

V3 System::separation(std::size_t i, std::size_t j) const {
  V3 d = x_[i] - x_[j];
  const double hx = 0.5 * box_.lx, hy = 0.5 * box_.ly;
  if (d.x > hx) d.x -= box_.lx;
  else if (d.x < -hx) d.x += box_.lx;
  if (d.y > hy) d.y -= box_.ly;
  else if (d.y < -hy) d.y += box_.ly;
  return d;
}

void System::setup() {
  rebuild();
  forces(false);
  ready_ = true;
}

// ---------------------------------------------------------------------------------------------

// Is the list built at xref still a superset of the contacts? With Delta_i the displacement since
// the build, a pair not listed (r_ref >= 1 + skin) cannot touch (r < 1) while
//   (a) max |Delta_i| <= skin/2  (the classic test), or
//   (b) 2 D + t J <= skin, with delta_i = Delta_i - t U_b(i) (t: time since the build, U_b: the
//       stream of grain i's cell layer at the build, x and y only), D = max |delta_i| over all
//       grains (a base grain has delta = -t U_b) and J = max |U_b+1 - U_b|. A pair more than
//       1 + 2D apart in z cannot close its vertical gap below 1 (the stream has no z part); a
//       closer one is in the same or adjacent layers (1 + 2D <= 1 + skin = layer height), so it
//       drifts apart by at most 2D + t J.
bool System::list_valid(double max_d2, double max_s2, double t_since_build) const {
  const double skin = np_.skin;
  if (max_d2 <= 0.25 * skin * skin) return true;
  if (!np_.streaming) return false;
  return 2 * std::sqrt(max_s2) + t_since_build * stream_jump_ <= skin;
}

// Velocity Verlet for grains [i0, i1): the closing half kick of the step just computed (`closing`),
// then the opening half kick and the drift of the next (`opening`), each grain's arithmetic in that
// order. `pass` selects the grains: 0 all, 1 those whose forces are complete after their own
// thread's pairs (no reaction from another thread), 2 the others. With `opening`, also the largest
// displacements since the build: plain, and in the mean-flow frame (the stream of the grain's cell
// layer at the build, times the time since the build, ts). The arrays are in cell order since the
// build, so a layer is a contiguous range of grains.
System::Displacement System::kick_drift(std::size_t i0, std::size_t i1, double ts, bool closing, bool opening,
                                        int pass) {
  const double dt = d_.dt, dtf = 0.5 * dt, im = 1.0 / kMass, ii = 1.0 / kInertia;
  V3* X = x_.data();
  V3* V = v_.data();
  V3* W = w_.data();
  const V3* F = f_.data();
  const V3* T = t_.data();
  const V3* XR = xref_.data();
  const std::uint8_t* FR = frozen_.data();
  const std::uint8_t* LT = late_.data();
  const V3* U = stream_.data();
  const std::int32_t* CS = cstart_.data();
  const std::size_t layer = static_cast<std::size_t>(cells_.nx) * cells_.ny;
  double maxd = 0, maxs = 0;
  for (int b = 0; b < cells_.nz; ++b) {
    const std::size_t lo = std::max<std::size_t>(i0, CS[b * layer]), hi = std::min<std::size_t>(i1, CS[(b + 1) * layer]);
    const double sx = ts * U[b].x, sy = ts * U[b].y;
    for (std::size_t i = lo; i < hi; ++i) {
      if (pass != 0 && (LT[i] != 0) != (pass == 2)) continue;
      V3 x = X[i];
      if (!FR[i]) {
        V3 v = V[i], w = W[i];
        if (closing) {
          v.x += dtf * im * F[i].x, v.y += dtf * im * F[i].y, v.z += dtf * im * F[i].z;
          w.x += dtf * ii * T[i].x, w.y += dtf * ii * T[i].y, w.z += dtf * ii * T[i].z;
        }
        if (opening) {
          v.x += dtf * im * F[i].x, v.y += dtf * im * F[i].y, v.z += dtf * im * F[i].z;
          w.x += dtf * ii * T[i].x, w.y += dtf * ii * T[i].y, w.z += dtf * ii * T[i].z;
          x.x += dt * v.x, x.y += dt * v.y, x.z += dt * v.z;
          X[i] = x;
        }
        V[i] = v, W[i] = w;
      }
      if (!opening) continue;
      const V3 xr = XR[i];
      const double ddx = x.x - xr.x, ddy = x.y - xr.y, ddz = x.z - xr.z;
      const double ex = ddx - sx, ey = ddy - sy;
      maxd = std::max(maxd, ddx * ddx + ddy * ddy + ddz * ddz);
      maxs = std::max(maxs, ex * ex + ey * ey + ddz * ddz);  // base grains too: delta = -S
    }
  }
  return {maxd, maxs};
}

void System::drift() {
  const int nt = threads();
  if (split_.size() != static_cast<std::size_t>(nt) + 1) set_split(nt);  // thread count changed
  const double ts = static_cast<double>(step_ + 1 - build_step_) * d_.dt;
  double maxd = 0, maxs = 0;
#pragma omp parallel num_threads(nt) reduction(max : maxd, maxs)
  {
    const int t = omp_get_thread_num();
    const Displacement d = kick_drift(split_[t], split_[t + 1], ts, false, true, 0);
    maxd = std::max(maxd, d.d2), maxs = std::max(maxs, d.s2);
  }
  disp_ = {maxd, maxs};
}

// Velocity Verlet, the closing half kick of a step fused with the opening half kick and the drift
// of the next (same arithmetic, in the same order, as separate steps: bit for bit the same), each
// thread on its own grains while their data are in its cache. Between calls the state is synchronous.
void System::run(long nsteps) {
  if (nsteps <= 0) return;
  if (!ready_) setup();
  peak_overlap_ = 0;
  drift();
  for (long s = 0; s < nsteps; ++s) {
    ++step_;
    if (!list_valid(disp_.d2, disp_.s2, static_cast<double>(step_ - build_step_) * d_.dt))
      rebuild();  // wraps and re-orders the arrays
    forces(true, s + 1 < nsteps);
    peak_overlap_ = std::max(peak_overlap_, max_overlap_);
  }
}

// ---------------------------------------------------------------------------------------------

double System::kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    if (frozen_[i]) continue;
    e += 0.5 * kMass * dot(v_[i], v_[i]) + 0.5 * kInertia * dot(w_[i], w_[i]);
  }
  return e;
}

double System::elastic_energy() const {
  double e = 0;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const V3 d = separation(pairs_[k].i, pairs_[k].j);
    const double r = std::sqrt(dot(d, d));
    if (r < 1.0) e += 0.5 * d_.kn * (1 - r) * (1 - r) + 0.5 * d_.kt * dot(shear_[k], shear_[k]);
  }
  if (wall_)
    for (std::size_t i = 0; i < x_.size(); ++i)
      if (!frozen_[i] && x_[i].z < wall_z_ + kRadius) e += 0.5 * d_.kn * std::pow(wall_z_ + kRadius - x_[i].z, 2);
  return e;
}

double System::potential_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < x_.size(); ++i)
    if (!frozen_[i]) e -= kMass * grav_.z * x_[i].z;
  return e;
}

V3 System::momentum() const {
  V3 p{};
  for (std::size_t i = 0; i < x_.size(); ++i)
    if (!frozen_[i]) p = p + kMass * v_[i];
  return p;
}

V3 System::base_force() const {
  V3 fb{};
  for (std::size_t i = 0; i < x_.size(); ++i)
    if (frozen_[i]) fb = fb + f_[i];
  return fb;
}

std::string System::check_health(double max_overlap, double zmin) const {
  char buf[256];
  for (std::size_t i = 0; i < x_.size(); ++i) {
    const V3 &x = x_[i], &v = v_[i];
    if (!std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z)) {
      std::snprintf(buf, sizeof buf, "grain %lld has a non-finite position or velocity at step %ld",
                    static_cast<long long>(tag_[i]), step_);
      return buf;
    }
    if (!frozen_[i] && x.z < zmin) {
      std::snprintf(buf, sizeof buf, "grain %lld left through the base: z = %.3f < %.3f at (x, y) = (%.3f, %.3f), step %ld",
                    static_cast<long long>(tag_[i]), x.z, zmin, x.x, x.y, step_);
      return buf;
    }
  }
  if (max_overlap_ > max_overlap) {
    // locate it
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      const V3 d = separation(pairs_[k].i, pairs_[k].j);
      const double ov = 1.0 - std::sqrt(dot(d, d));
      if (ov >= max_overlap_ * (1 - 1e-12)) {
        const V3& p = x_[pairs_[k].i];
        std::snprintf(buf, sizeof buf,
                      "overlap %.4f d between grains %lld and %lld exceeds %.4f d at (%.3f, %.3f, %.3f), step %ld",
                      ov, static_cast<long long>(tag_[pairs_[k].i]), static_cast<long long>(tag_[pairs_[k].j]),
                      max_overlap, p.x, p.y, p.z, step_);
        return buf;
      }
    }
    std::snprintf(buf, sizeof buf, "overlap %.4f d exceeds %.4f d at step %ld", max_overlap_, max_overlap, step_);
    return buf;
  }
  return "";
}

System::State System::state() const {
  State s;
  s.step = step_;
  s.rebuilds = rebuilds_;
  s.build_step = build_step_;
  s.stream = stream_;
  s.x = x_, s.v = v_, s.w = w_, s.f = f_, s.t = t_, s.xref = xref_;
  s.tag = tag_;
  s.frozen = frozen_;
  s.pairs = pairs_;
  s.shear = shear_;
  s.max_overlap = max_overlap_;
  return s;
}

void System::restore(const State& s) {
  const std::size_t n = s.x.size();
  if (s.v.size() != n || s.w.size() != n || s.f.size() != n || s.t.size() != n || s.xref.size() != n ||
      s.tag.size() != n || s.frozen.size() != n || s.pairs.size() != s.shear.size())
    throw std::runtime_error("dem: inconsistent checkpoint state");
  step_ = s.step;
  rebuilds_ = s.rebuilds;
  x_ = s.x, v_ = s.v, w_ = s.w, f_ = s.f, t_ = s.t, xref_ = s.xref;
  tag_ = s.tag;
  frozen_ = s.frozen;
  // The arrays are in the cell order of the last build (of xref): binning xref again must give
  // the identity, and the list built from it the stored one.
  bin(xref_);
  for (std::size_t i = 0; i < n; ++i)
    if (perm_[i] != static_cast<std::int32_t>(i))
      throw std::runtime_error("dem: checkpoint arrays are not in the cell order of their list build");
  build_list();
  if (pairs_.size() != s.pairs.size())
    throw std::runtime_error("dem: checkpoint neighbour list does not rebuild identically");
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    if (pairs_[k].i != s.pairs[k].i || pairs_[k].j != s.pairs[k].j)
      throw std::runtime_error("dem: checkpoint neighbour list does not rebuild identically");
  if (s.stream.size() != static_cast<std::size_t>(cells_.nz))
    throw std::runtime_error("dem: checkpoint mean-flow table does not match its cell layers");
  stream_ = s.stream;
  build_step_ = s.build_step;
  stream_jump_ = max_jump(stream_);
  shear_ = s.shear;
  for (std::size_t k = 0; k < shear_.size(); ++k)
    touch_[k] = (shear_[k].x != 0.0 || shear_[k].y != 0.0 || shear_[k].z != 0.0) ? 1 : 0;
  max_overlap_ = s.max_overlap;
  ready_ = true;
}

}  // namespace stripes::dem
