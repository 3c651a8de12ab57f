#include "stripes/base/base_state.hpp"

#include <petscsnes.h>

#include <algorithm>
#include <cmath>

#include "stripes/io/error.hpp"
#include "stripes/io/petsc.hpp"
#include "stripes/rheology/wellposed.hpp"

namespace stripes::base {
namespace {

std::string fmt(double x) { return io::format_number(x, 6); }

struct Ctx {
  const model::ColumnModel* model;
  model::Frame frame{};           // the iterate's velocity is measured from the start's surface velocity
  double phi_lo = 0, phi_hi = 0;  // Φ's range over its valid I-range (model C)
  double newton_step = INFINITY;  // the last full Newton step relative to the state, block by block
  double best = INFINITY;         // the smallest so far
  int stuck = 0;                  // steps in a row that did not halve it
  double floor = 0;               // the largest step since they stopped halving
  bool at_floor = false;          // converged to the round-off floor rather than to stol
  bool stalled = false;           // stuck at a floor above kFloor
};

Eigen::VectorXd copy(Vec x) {
  PetscInt n;
  VecGetSize(x, &n);
  const PetscScalar* a;
  VecGetArrayRead(x, &a);
  Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(a, n);
  VecRestoreArrayRead(x, &a);
  return q;
}

bool in_domain(const model::ColumnModel& m, const Eigen::VectorXd& q, const model::Frame& frame) {
  try {
    m.steady_residual(q, frame);
    return true;
  } catch (const std::domain_error&) {
    return false;
  }
}

PetscErrorCode form_function(SNES snes, Vec x, Vec f, void* p) {
  PetscFunctionBeginUser;
  auto* ctx = static_cast<Ctx*>(p);
  Eigen::VectorXd R;
  try {
    R = ctx->model->steady_residual(copy(x), ctx->frame);
  } catch (const std::domain_error&) {
    PetscCall(SNESSetFunctionDomainError(snes));
    PetscFunctionReturn(0);
  }
  PetscScalar* fa;
  PetscCall(VecGetArray(f, &fa));
  for (Eigen::Index i = 0; i < R.size(); ++i) fa[i] = R(i);
  PetscCall(VecRestoreArray(f, &fa));
  PetscFunctionReturn(0);
}

PetscErrorCode form_jacobian(SNES snes, Vec x, Mat J, Mat P, void* p) {
  PetscFunctionBeginUser;
  auto* ctx = static_cast<Ctx*>(p);
  const PetscInt n = ctx->model->layout().steady_size();
  Eigen::MatrixXcd Jc, Bc;
  try {
    model::Tangent(*ctx->model, copy(x), ctx->frame).assemble(0.0, 0.0, Jc, Bc);
  } catch (const std::domain_error&) {
    PetscCall(SNESSetJacobianDomainError(snes));
    PetscFunctionReturn(0);
  }
  PetscScalar* a;
  PetscCall(MatDenseGetArray(P, &a));  // column major
  for (PetscInt j = 0; j < n; ++j)
    for (PetscInt i = 0; i < n; ++i) a[i + j * n] = Jc(i, j).real();
  PetscCall(MatDenseRestoreArray(P, &a));
  PetscCall(MatAssemblyBegin(P, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(P, MAT_FINAL_ASSEMBLY));
  if (J != P) {
    PetscCall(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  }
  PetscFunctionReturn(0);
}

// The largest λ <= 1 for which x − λ y keeps a tenth of each bounded quantity's distance to its
// bound, all of them linear in λ: the shear u' at the flux points (γ̇ > 0), p (models I) and
// φ in Φ's range (model C). A step that would still leave the laws' domain is halved.
PetscErrorCode pre_check(SNESLineSearch, Vec X, Vec Y, PetscBool* changed, void* p) {
  PetscFunctionBeginUser;
  auto* ctx = static_cast<Ctx*>(p);
  const auto& m = *ctx->model;
  const auto& L = m.layout();
  const auto kind = m.physics().kind;
  *changed = PETSC_FALSE;
  const Eigen::VectorXd x = copy(X), y = copy(Y);
  // The full step estimates the iterate's error. Block by block: the velocity can be small beside
  // p or φ (near arrest) and must converge too.
  auto rel = [](const Eigen::VectorXd& d, const Eigen::VectorXd& v) {
    const double size = v.lpNorm<Eigen::Infinity>();
    return d.lpNorm<Eigen::Infinity>() / (size > 0 ? size : 1.0);
  };
  ctx->newton_step = std::max(rel(y.head(3 * L.nn), x.head(3 * L.nn)), rel(y.tail(L.nf), x.tail(L.nf)));
  ctx->stuck = ctx->newton_step < 0.5 * ctx->best ? 0 : ctx->stuck + 1;
  ctx->floor = ctx->stuck > 0 ? std::max(ctx->floor, ctx->newton_step) : 0.0;
  ctx->best = std::min(ctx->best, ctx->newton_step);
  if (kind == model::Kind::newtonian) PetscFunctionReturn(0);  // linear, no domain
  constexpr double keep = 0.1;
  double lam = 1.0;
  auto limit = [&](double dist, double rate) {  // dist − λ rate >= keep dist
    if (dist > 0 && rate > 0) lam = std::min(lam, (1 - keep) * dist / rate);
  };
  const Eigen::VectorXd du = m.column().node_to_flux_dz() * x.segment(L.vel(0, 0), L.nn);
  const Eigen::VectorXd dy = m.column().node_to_flux_dz() * y.segment(L.vel(0, 0), L.nn);
  for (Eigen::Index k = 0; k < du.size(); ++k) limit(du(k), dy(k));
  for (int k = 0; k < L.nf; ++k) {
    const double s = x(L.scalar(k)), ys = y(L.scalar(k));
    if (kind == model::Kind::compressible) {
      limit(s - ctx->phi_lo, ys);
      limit(ctx->phi_hi - s, -ys);
    } else {
      limit(s, ys);
    }
  }
  for (int halvings = 0; halvings < 60 && !in_domain(m, x - lam * y, ctx->frame); ++halvings) lam *= 0.5;
  if (lam < 1.0) {
    PetscCall(VecScale(Y, lam));
    *changed = PETSC_TRUE;
  }
  PetscFunctionReturn(0);
}

// Converged when the last full Newton step was below stol of the state (the update then leaves an
// error of its square), or when the steps have stopped shrinking, all below kFloor since: the state
// is ill-conditioned (ν = Iμ'/μ → 0, Φ → 0) and known to the largest of those steps, which is
// reported. Steps stuck above kFloor once small (< kStall) are a floor no start can lower.
constexpr double kFloor = 1e-6, kStall = 1e-4;

PetscErrorCode converged(SNES snes, PetscInt it, PetscReal xnorm, PetscReal snorm, PetscReal fnorm,
                         SNESConvergedReason* reason, void* p) {
  PetscFunctionBeginUser;
  auto* ctx = static_cast<Ctx*>(p);
  PetscCall(SNESConvergedDefault(snes, it, xnorm, snorm, fnorm, reason, nullptr));
  if (*reason < 0) PetscFunctionReturn(0);
  PetscReal atol, rtol, stol;
  PetscInt maxit, maxf;
  PetscCall(SNESGetTolerances(snes, &atol, &rtol, &stol, &maxit, &maxf));
  *reason = SNES_CONVERGED_ITERATING;
  if (it == 0) PetscFunctionReturn(0);
  if (ctx->newton_step <= stol) {
    *reason = SNES_CONVERGED_SNORM_RELATIVE;
  } else if (ctx->stuck >= 3 && ctx->floor <= kFloor) {
    ctx->at_floor = true;
    *reason = SNES_CONVERGED_SNORM_RELATIVE;
  } else if (ctx->stuck >= 6 && ctx->best < kStall) {
    ctx->stalled = true;
    *reason = SNES_DIVERGED_LOCAL_MIN;
  }
  PetscFunctionReturn(0);
}

using io::petsc_check;

// The converged state moved into the frame of its own surface (the start's may be far off: a start 20 %
// off in I has a surface velocity 20 % off), then two Newton steps there, with a dense LU of the same
// Jacobian: the deviation from the surface velocity is then known to round-off of its own size, where
// the state is weakly determined (model I, Jop beads, 25°, n = 16: I at the outermost flux point
// within 4.6e-12 of I_θ, against 5.5e-10 in the start's frame and 1.3e-11 in absolute velocities).
// Kept as converged where a step would leave the laws' domain.
void polish_in_surface_frame(const model::ColumnModel& m, Result& res) {
  Eigen::VectorXd x = res.q;
  const model::Frame frame = m.surface_frame(x);
  const int n = m.layout().steady_size();
  try {
    for (int step = 0; step < 2; ++step) {
      Eigen::MatrixXcd J, B;
      model::Tangent(m, x, frame).assemble(0.0, 0.0, J, B);
      const Eigen::MatrixXd Js = J.real().topLeftCorner(n, n);
      x -= Js.partialPivLu().solve(m.steady_residual(x, frame));
    }
    m.steady_residual(x, frame);  // still inside the laws' domain
  } catch (const std::domain_error&) {
    return;
  }
  res.q_rel = x;
  res.frame = frame;
  res.q = m.absolute(x, frame);
}

}  // namespace

Branch select_branch(const model::Physics& ph, const std::string& which) {
  Branch b;
  if (ph.kind == model::Kind::newtonian) return b;
  const double t = std::tan(ph.theta);
  const auto& law = *ph.friction;
  const double deg = ph.theta * 180.0 / M_PI;
  b.roots = rheology::solve_mu(law, t);
  if (b.roots.empty()) {
    const auto r = law.valid_range();
    const double mu_lo = law.mu(r.lo);
    // A law given on a finite range (a fitted polynomial, a table) is known only there: beyond its
    // ends the case says nothing, which is not the statement that no steady flow exists.
    if (t < mu_lo) {
      if (r.lo > 0)
        throw io::NoSolution("outside the law's range: tan(theta) = " + fmt(t) + " (theta = " + fmt(deg) +
                             " deg) is below mu at the lowest I of its range, mu(" + fmt(r.lo) + ") = " + fmt(mu_lo) +
                             "; a steady flow would need I below the range where the law was given (an "
                             "extrapolation: extend the law's range, or its measurements)");
      throw io::NoSolution("arrested: tan(theta) = " + fmt(t) + " (theta = " + fmt(deg) +
                           " deg) is below the friction at the lowest I, mu(" + fmt(r.lo) + ") = " + fmt(mu_lo) +
                           "; no steady uniform flow exists");
    }
    if (std::isfinite(r.hi)) {
      double mu_max = mu_lo;
      for (int i = 0; i <= 200; ++i) mu_max = std::max(mu_max, law.mu(r.lo + (r.hi - r.lo) * i / 200.0));
      throw io::NoSolution("outside the law's range: tan(theta) = " + fmt(t) + " (theta = " + fmt(deg) +
                           " deg) exceeds mu(I) on the whole range where the law was given, [" + fmt(r.lo) + ", " +
                           fmt(r.hi) + "] (largest mu there " + fmt(mu_max) + ", at the top of the range mu(" +
                           fmt(r.hi) + ") = " + fmt(law.mu(r.hi)) + "); whether a steady flow exists at larger I "
                           "the law does not say (an extrapolation: extend its range, or its measurements)");
    }
    throw io::NoSolution("accelerating: tan(theta) = " + fmt(t) + " (theta = " + fmt(deg) +
                         " deg) exceeds mu(I) on its whole valid range; no steady uniform flow exists");
  }
  if (which == "rising" || which == "falling") {
    for (std::size_t i = 0; i < b.roots.size() && b.chosen < 0; ++i)
      if ((which == "rising") == (b.roots[i].dmu > 0)) b.chosen = static_cast<int>(i);
    if (b.chosen < 0)
      throw io::NoSolution("no root of mu(I) = tan(theta) on the " + which + " branch (" +
                           std::to_string(b.roots.size()) + " root(s) on the other); set -base_branch");
  } else {
    char* end = nullptr;
    const long idx = std::strtol(which.c_str(), &end, 10);
    if (*end != '\0' || idx < 0 || idx >= static_cast<long>(b.roots.size()))
      throw io::InputError("option -base_branch: value '" + which + "' is not allowed; expected rising, falling or a root index 0.." +
                           std::to_string(b.roots.size() - 1));
    b.chosen = static_cast<int>(idx);
  }
  b.I_theta = b.roots[b.chosen].I;
  // I = 0 is a layer at rest (γ̇ = 0), where the μ(I) stress is undefined: the flow is arrested.
  // Where μ is flat to round-off (|ν| = |Iμ'/μ| below 1e-12) the root is noise, not a flow. A
  // falling-branch root (ν < 0) is a steady state like any other (its stability is another matter).
  const double nu = b.I_theta > 0 ? rheology::nu(law, b.I_theta) : 0.0;
  if (!(std::abs(nu) > 1e-12)) {
    const std::string where = "mu(I) = tan(theta) = " + fmt(t) + " (theta = " + fmt(deg) + " deg) at I = " +
                              fmt(b.I_theta) + ", where nu = I mu'/mu = " + fmt(nu) + " leaves I undetermined";
    if (b.I_theta < 1) throw io::NoSolution("arrested: " + where + "; the layer does not flow");
    throw io::NoSolution("accelerating: " + where + "; no steady uniform flow is resolved");
  }
  if (ph.dilatancy) {
    const auto r = ph.dilatancy->valid_range();
    double phi = NAN;
    try {
      phi = ph.dilatancy->phi(b.I_theta);
    } catch (const std::exception&) {
    }
    if (!(b.I_theta >= r.lo && b.I_theta <= r.hi) || !(phi > 0))
      throw io::NoSolution(
          "no physical steady state at theta = " + fmt(deg) + " deg: " +
          (std::isfinite(phi) && phi <= 0
               ? "Phi(I_theta = " + fmt(b.I_theta) + ") = " + fmt(phi) + " <= 0, the uniform flow would hold no grains"
               : "I_theta = " + fmt(b.I_theta) + " is outside the dilatancy law's valid range [" + fmt(r.lo) + ", " +
                     fmt(r.hi) + "]"));
  }
  return b;
}

void set_incompressible_density(model::Physics& ph, const Branch& b) {
  if (ph.kind == model::Kind::incompressible && ph.dilatancy) ph.phi_const = ph.dilatancy->phi(b.I_theta);
}

double bagnold_velocity(double z, double h, double theta, double I, double phi, double p_min) {
  // P₀ = 0 keeps its own (algebraically equal) form: the earlier starts, hence states, to the bit.
  if (!(p_min > 0)) return (2.0 / 3.0) * I * std::sqrt(phi * std::cos(theta)) * (std::pow(h, 1.5) - std::pow(h - z, 1.5));
  // U' = I sqrt(P + P₀) with P = φ cos θ (h − z): the same integral, shifted by P₀.
  const double a = phi * std::cos(theta);
  return (2.0 / 3.0) * I / a * (std::pow(a * h + p_min, 1.5) - std::pow(a * (h - z) + p_min, 1.5));
}

Eigen::VectorXd initial_guess(const model::ColumnModel& m, const Branch& b) {
  const auto& ph = m.physics();
  const auto& L = m.layout();
  const auto& col = m.column();
  const double h = ph.depth, ct = std::cos(ph.theta);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(L.steady_size());
  if (ph.kind == model::Kind::newtonian) return q;  // linear problem: one Newton step
  const double phi = ph.kind == model::Kind::compressible ? ph.dilatancy->phi(b.I_theta) : ph.phi_const;
  for (int j = 0; j < L.nn; ++j) q(L.vel(0, j)) = bagnold_velocity(col.z_nodes()(j), h, ph.theta, b.I_theta, phi, ph.p_min);
  for (int k = 0; k < L.nf; ++k)
    q(L.scalar(k)) = ph.kind == model::Kind::compressible ? phi : phi * ct * (h - col.z_flux()(k));
  return q;
}

Result solve(const model::ColumnModel& m, const Eigen::VectorXd& guess, const std::string& prefix) {
  const PetscInt n = m.layout().steady_size();
  Ctx ctx{&m};
  if (m.physics().kind == model::Kind::compressible) {
    const auto& law = *m.physics().dilatancy;
    const auto r = law.valid_range();
    const double a = law.phi(r.lo), b = law.phi(r.hi);
    ctx.phi_lo = std::max(0.0, std::min(a, b));
    ctx.phi_hi = std::max(a, b);
  }
  io::Owned<SNES, SNESDestroy> snes;
  io::Owned<Vec, VecDestroy> x, r;
  io::Owned<Mat, MatDestroy> J;
  SNESLineSearch ls;
  petsc_check(SNESCreate(PETSC_COMM_SELF, snes.out()), "SNESCreate");
  petsc_check(SNESSetOptionsPrefix(snes, prefix.c_str()), "prefix");
  petsc_check(VecCreateSeq(PETSC_COMM_SELF, n, x.out()), "VecCreate");
  petsc_check(VecDuplicate(x, r.out()), "VecDuplicate");
  petsc_check(MatCreateSeqDense(PETSC_COMM_SELF, n, n, nullptr, J.out()), "MatCreate");
  petsc_check(SNESSetFunction(snes, r, form_function, &ctx), "SNESSetFunction");
  petsc_check(SNESSetJacobian(snes, J, J, form_jacobian, &ctx), "SNESSetJacobian");
  // The sqrt map puts O(n²/h) entries into the surface rows, so the round-off floor of |F| grows with
  // the degree and no fixed |F| tolerance fits all degrees. Newton converges quadratically: once a
  // full step is below 1e-9 of the solution, the remaining error is at round-off (stol).
  petsc_check(SNESSetTolerances(snes, 0.0, 0.0, 1e-9, 50, 1000), "SNESSetTolerances");
  petsc_check(SNESSetConvergenceTest(snes, converged, &ctx, nullptr), "SNESSetConvergenceTest");
  KSP ksp;
  PC pc;
  petsc_check(SNESGetKSP(snes, &ksp), "SNESGetKSP");
  petsc_check(KSPSetType(ksp, KSPPREONLY), "KSPSetType");
  petsc_check(KSPGetPC(ksp, &pc), "KSPGetPC");
  petsc_check(PCSetType(pc, PCLU), "PCSetType");
  petsc_check(SNESSetFromOptions(snes), "SNESSetFromOptions");
  petsc_check(SNESGetLineSearch(snes, &ls), "SNESGetLineSearch");
  petsc_check(SNESLineSearchSetPreCheck(ls, pre_check, &ctx), "SNESLineSearchSetPreCheck");
  // Newton works in the frame of the start's surface: the corrections then carry the velocity's
  // deviation from its surface value to round-off of its own size (model::Frame).
  Eigen::VectorXd start = guess;
  ctx.frame = m.surface_frame(start);
  PetscScalar* xa;
  petsc_check(VecGetArray(x, &xa), "VecGetArray");
  for (PetscInt i = 0; i < n; ++i) xa[i] = start(i);
  petsc_check(VecRestoreArray(x, &xa), "VecRestoreArray");
  // A failure inside the solve is reported as a Newton failure, in one line, not as a traceback.
  petsc_check(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr), "PetscPushErrorHandler");
  const PetscErrorCode ierr = SNESSolve(snes, nullptr, x);
  petsc_check(PetscPopErrorHandler(), "PetscPopErrorHandler");

  Result res;
  SNESConvergedReason reason = SNES_DIVERGED_INNER;
  PetscReal fnorm = NAN;
  if (!ierr) {
    petsc_check(SNESGetConvergedReason(snes, &reason), "reason");
    petsc_check(SNESGetFunctionNorm(snes, &fnorm), "fnorm");
  }
  petsc_check(SNESGetIterationNumber(snes, &res.iterations), "its");
  res.residual_norm = fnorm;
  res.reason = ctx.at_floor ? "CONVERGED_TO_ROUNDOFF_FLOOR" : ctx.stalled ? "STALLED_AT_ROUNDOFF_FLOOR" : SNESConvergedReasons[reason];
  res.accuracy = ctx.at_floor ? ctx.floor : ctx.newton_step;
  res.q_rel.resize(n);
  const PetscScalar* ca;
  petsc_check(VecGetArrayRead(x, &ca), "VecGetArrayRead");
  for (PetscInt i = 0; i < n; ++i) res.q_rel(i) = ca[i];
  petsc_check(VecRestoreArrayRead(x, &ca), "VecRestoreArrayRead");
  res.frame = ctx.frame;
  res.q = m.absolute(res.q_rel, res.frame);
  if (ierr) {
    const char* text = nullptr;
    PetscErrorMessage(ierr, &text, nullptr);
    throw NewtonFailure("Newton failed with PETSc error " + std::to_string(ierr) + " (" + (text ? text : "?") + ")", false);
  }
  if (ctx.stalled)
    throw NewtonFailure("Newton stalls at its round-off floor: steps of up to " + fmt(ctx.floor) +
                            " of the state after " + std::to_string(res.iterations) + " iterations, above the " +
                            fmt(kFloor) + " it accepts",
                        true);
  if (reason <= 0)
    throw NewtonFailure("Newton did not converge (" + res.reason + " after " + std::to_string(res.iterations) +
                            " iterations, |F| = " + fmt(fnorm) + ", smallest Newton step " + fmt(ctx.best) + " of the state)",
                        false);

  polish_in_surface_frame(m, res);
  const auto& L = m.layout();
  const auto& col = m.column();
  const auto& ph = m.physics();
  const Eigen::VectorXd U = res.q.segment(L.vel(0, 0), L.nn);
  res.surface_velocity = U(L.nn - 1);
  res.mean_velocity = col.node_weights().dot(U) / ph.depth;
  res.froude = res.mean_velocity / std::sqrt(ph.depth * std::cos(ph.theta));
  res.phi_mean = col.node_weights().dot(m.phi_nodes(res.q)) / ph.depth;
  return res;
}

namespace {

// The branch's I-range where the laws define a flow: the monotone piece of μ(I) holding I, cut to
// Φ's valid range.
rheology::Interval flow_range(const model::Physics& ph, double I) {
  rheology::Interval r{0.0, INFINITY};
  for (const auto& br : rheology::branches(*ph.friction))
    if (I >= br.range.lo && I <= br.range.hi) r = br.range;
  if (ph.dilatancy) {
    const auto d = ph.dilatancy->valid_range();
    r = {std::max(r.lo, d.lo), std::min(r.hi, d.hi)};
  }
  return r;
}

// A moderate flow on the branch, I = 0.1 where it has one: Newton from the uniform-I start is
// routine there.
double reference_I(const rheology::Interval& r) {
  if (r.lo < 0.1 && 0.1 < r.hi) return 0.1;
  return std::isfinite(r.hi) ? 0.5 * (r.lo + r.hi) : 2.0 * r.lo;
}

// The same layer at the angle where I is the uniform-flow inertial number, θ = atan μ(I).
model::Physics at_inertial_number(model::Physics ph, double I) {
  ph.theta = std::atan(ph.friction->mu(I));
  if (ph.kind == model::Kind::incompressible && ph.dilatancy) ph.phi_const = ph.dilatancy->phi(I);
  return ph;
}

std::string deg(double theta) { return fmt(theta * 180.0 / M_PI) + " deg"; }

// What makes a state ill-conditioned: ν = Iμ'/μ → 0 leaves I, hence the velocity, weakly
// determined by μ(I) = tan θ, and Φ → 0 leaves φ weakly determined by p.
std::string conditioning(const model::Physics& ph, const Branch& b) {
  if (ph.kind == model::Kind::newtonian) return "model N";
  std::string s = "I_theta = " + fmt(b.I_theta) + ", nu = I mu'/mu = " + fmt(rheology::nu(*ph.friction, b.I_theta));
  if (ph.kind == model::Kind::compressible) s += ", Phi(I_theta) = " + fmt(ph.dilatancy->phi(b.I_theta));
  return s;
}

}  // namespace

Result steady_state(const model::ColumnModel& m, const Branch& b, const Eigen::VectorXd& guess,
                    const std::string& prefix) {
  std::string direct;
  try {
    return solve(m, guess, prefix);
  } catch (const NewtonFailure& e) {
    if (e.stalled || m.physics().kind == model::Kind::newtonian)
      throw io::NoSolution("no converged steady state at theta = " + deg(m.physics().theta) + " (" + conditioning(m.physics(), b) + "): " + e.what());
    direct = e.what();
  }
  // Continuation along the branch, geometric in I, from a moderate flow to I_θ; each step starts
  // from the last converged state moved by the change of the uniform-I state, and is halved when
  // Newton fails.
  const auto& ph = m.physics();
  const double I0 = reference_I(flow_range(ph, b.I_theta));
  const double theta0 = std::atan(ph.friction->mu(I0));
  auto refuse = [&](const std::string& why) {
    return io::NoSolution("no converged steady state at theta = " + deg(ph.theta) + " (" + conditioning(ph, b) +
                          "): " + direct + "; " + why);
  };
  if (!(I0 > 0) || I0 == b.I_theta) throw refuse("no other state on the branch to continue from");
  Branch bk = b;
  bk.I_theta = I0;
  const model::ColumnModel m0(at_inertial_number(ph, I0), m.column());
  Eigen::VectorXd start = initial_guess(m0, bk), q;
  try {
    q = solve(m0, start, prefix).q;
  } catch (const NewtonFailure& e) {
    throw refuse("nor at the continuation's start theta = " + deg(theta0) + ": " + e.what());
  }
  double t = 0, dt = 0.25;
  for (int steps = 1;; ++steps) {
    const double tn = std::min(1.0, t + dt);
    bk.I_theta = tn < 1 ? I0 * std::pow(b.I_theta / I0, tn) : b.I_theta;
    const model::ColumnModel mid(tn < 1 ? at_inertial_number(ph, bk.I_theta) : ph, m.column());
    const Eigen::VectorXd next = initial_guess(mid, bk);
    try {
      Result r = solve(mid, q + (next - start), prefix);
      if (tn == 1) {
        r.continuation_steps = steps;
        r.continuation_from_theta = theta0;
        return r;
      }
      t = tn;
      q = r.q;
      start = next;
      dt = std::min(2 * dt, 0.5);
    } catch (const NewtonFailure& e) {
      dt *= 0.5;
      if (e.stalled || dt < 1.0 / 1024)
        throw refuse("continuation from theta = " + deg(theta0) + " stops at theta = " + deg(mid.physics().theta) +
                     ": " + e.what());
    }
  }
}

}  // namespace stripes::base
