// stripes bench dispersion <case>: SLEPc shift-and-invert against dense QZ on the same k-sweep,
// timed side by side in one run, at the lowest degree whose rightmost finite eigenvalue is converged to
// 1e-8 (relative, against a reference degree). A benchmark: it prints, it asserts nothing.
#include <chrono>
#include <cstdio>

#include "command.hpp"
#include "problem.hpp"
#include "stripes/io/error.hpp"
#include "stripes/io/options.hpp"
#include "sweep.hpp"

namespace stripes::apps {
namespace {

using clk = std::chrono::steady_clock;

// The rightmost finite eigenvalue each solver returns (the verdicts' own definition, spectrum.hpp;
// no classification: the rows time solvers, not verdicts).
double rightmost_re(const model::Tangent& t, double k, stability::Solver solver, stability::SlepcSettings st,
                    double infinite_factor, bool sparse = false) {
  st.sparse_lu = sparse;
  const auto op = stability::operators(t, 0.0, k);
  const auto ev = solver == stability::Solver::qz ? stability::solve_dense_qz(op, false) : stability::solve_slepc(op, st);
  return stability::finite_part(ev, static_cast<int>(op.A.rows()), stability::infinite_bound(op, infinite_factor)).rightmost_re();
}

int run(Context& ctx) {
  Problem p = read_problem(ctx);
  SweepOptions s = read_sweep(ctx, p);
  io::Options o(ctx.comm, "bench_", "Benchmark");
  const PetscInt num = o.integer("-k_num", "number of wavenumbers of the timed sweep", 100, io::int_in(2, 100000));
  const PetscInt nref = o.integer("-reference_degree", "column degree of the reference solution", 32, io::int_in(8, 400));
  const double target = o.real("-accuracy", "relative accuracy the benchmark degree must reach [-]", 1e-8, io::positive());
  o.end();
  ctx.check_options(true);
  if (ctx.help) return 0;
  const double kmin = s.k.front(), kmax = s.k.back();
  const std::vector<double> k = spaced_grid(kmin, kmax, static_cast<int>(num), true);
  const double inf = s.spectral.settings.classify.infinite_factor;

  stability::SlepcSettings st = s.slepc;
  Solved ref = solve_at_degree(p, static_cast<int>(nref));
  const model::Tangent tref = ref.base.tangent(*ref.model);
  std::vector<double> sref(num);
  for (PetscInt i = 0; i < num; ++i) sref[i] = rightmost_re(tref, k[i], stability::Solver::qz, st, inf);

  // Lowest degree converged to `target` over the whole sweep.
  int degree = 0;
  std::unique_ptr<Solved> at;
  for (int n = 8; n < nref; n += 2) {
    auto cand = std::make_unique<Solved>(solve_at_degree(p, n));
    const model::Tangent t = cand->base.tangent(*cand->model);
    double err = 0;
    for (PetscInt i = 0; i < num; i += std::max<PetscInt>(1, num / 10))
      err = std::max(err, std::abs(rightmost_re(t, k[i], stability::Solver::qz, st, inf) - sref[i]) / std::max(std::abs(sref[i]), 1e-3));
    if (err < target) {
      degree = n;
      at = std::move(cand);
      break;
    }
  }
  if (!at)
    throw io::NoSolution("no column degree below the reference degree " + std::to_string(nref) +
                         " reaches the relative accuracy " + io::format_number(target, 3) +
                         " at every checked wavenumber (raise -bench_reference_degree or -bench_accuracy)");
  const model::Tangent t = at->base.tangent(*at->model);

  struct Row {
    const char* name;
    stability::Solver solver;
    bool sparse;
    double seconds = 0, err = 0;
  } rows[3] = {{"SLEPc shift-invert, dense LU", stability::Solver::slepc, false},
               {"SLEPc shift-invert, MUMPS", stability::Solver::slepc, true},
               {"dense QZ (LAPACK)", stability::Solver::qz, false}};
  for (auto& r : rows) {
    const auto t0 = clk::now();
    std::vector<double> got(num);
    for (PetscInt i = 0; i < num; ++i) got[i] = rightmost_re(t, k[i], r.solver, st, inf, r.sparse);
    r.seconds = std::chrono::duration<double>(clk::now() - t0).count();
    for (PetscInt i = 0; i < num; ++i)
      r.err = std::max(r.err, std::abs(got[i] - sref[i]) / std::max(std::abs(sref[i]), 1e-3));
  }
  ctx.check_options(false);  // after the SLEPc runs have read their options
  if (ctx.rank != 0) return 0;
  std::printf("bench dispersion: model %s, %d-point log k-sweep on [%g, %g], column degree %d (%d unknowns),\n",
              model::kind_name(p.physics.kind).c_str(), static_cast<int>(num), kmin, kmax, degree, at->model->layout().size());
  std::printf("the lowest degree whose leading growth rate is within %.0e of degree %d; one process, same run.\n", target,
              static_cast<int>(nref));
  std::printf("%-28s %12s %14s %16s\n", "solver", "wall [s]", "per k [ms]", "max rel. error");
  for (const auto& r : rows)
    std::printf("%-28s %12.4f %14.3f %16.2e\n", r.name, r.seconds, 1e3 * r.seconds / num, r.err);
  std::printf("speed-up over dense QZ: SLEPc/dense LU %.2fx, SLEPc/MUMPS %.2fx (nev = %d, target %g)\n",
              rows[2].seconds / rows[0].seconds, rows[2].seconds / rows[1].seconds, st.nev, st.target.real());
  return 0;
}

const Command reg{"bench dispersion", "benchmark: SLEPc shift-invert vs dense QZ on a k-sweep (prints timings)", &run,
                  {"flow_", "rheology_", "column_", "base_", "dispersion_", "bench_", "eps_", "st_"}, Outputs::none};

}  // namespace
}  // namespace stripes::apps
