// stripes bench accuracy <case>: speed against accuracy of the depth discretizations (column
// method x map x resolution) and of the eigensolvers on the same operators, at several k, all timed
// side by side in one run. Errors are relative to a certified reference (Chebyshev at a high degree);
// the `verdict` rows are the answer of the verdict logic (dense QZ at n and at a non-nested check
// resolution, stability/dispersion.hpp), with whether it certified it. A benchmark: it prints and
// writes its table, it asserts nothing.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include "command.hpp"
#include "problem.hpp"
#include "spectral.hpp"
#include "stripes/io/csv.hpp"
#include "stripes/io/error.hpp"
#include "stripes/io/h5.hpp"
#include "stripes/io/options.hpp"
#include "stripes/stability/dispersion.hpp"

namespace stripes::apps {
namespace {

using clk = std::chrono::steady_clock;
using cplx = std::complex<double>;

// qz, slepc, slepc_mumps: one eigensolve at n (operators assembled included); verdict: the
// certified answer.
enum class Path { qz = 0, slepc = 1, slepc_mumps = 2, verdict = 3 };
const char* path_name(Path s) {
  switch (s) {
    case Path::qz: return "qz";
    case Path::slepc: return "slepc";
    case Path::slepc_mumps: return "slepc_mumps";
    case Path::verdict: return "verdict";
  }
  return "?";
}
constexpr Path kPaths[] = {Path::qz, Path::slepc, Path::slepc_mumps, Path::verdict};

struct Discretization {
  column::Method method;
  column::Map map;
};

struct Row {
  Discretization disc;
  int n = 0, unknowns = 0;
  Path path = Path::qz;
  double k = 0, seconds = NAN, error = NAN;
  double assembly = NAN;   // seconds of the operators alone at this k (part of `seconds`)
  bool rightmost = false;  // the rightmost eigenvalue returned is the reference mode (no spurious one right of it)
  bool certified = false;  // verdict rows: a converged candidate with a stable/unstable verdict
  std::string verdict;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string w; std::getline(in, w, ',');)
    if (!w.empty()) out.push_back(w);
  return out;
}

std::vector<int> resolutions(const std::vector<double>& v, const std::string& option) {
  std::vector<int> out;
  for (double x : v) {
    if (x != std::round(x) || x < 4 || x > 2000)
      throw io::InputError("option -bench_" + option + ": value '" + io::format_number(x, 6) +
                           "' is not an integer in [4, 2000]");
    out.push_back(static_cast<int>(x));
  }
  return out;
}

// The verdict at n on d, certified against the default check level (no refinement).
std::unique_ptr<study::FlowProblem> pair_problem(const Problem& p, Discretization d, int n) {
  stability::DispersionSettings ds;
  ds.auto_refine = false;
  Problem at{p.physics, p.branch, solve_on(p, column::Column(n, p.physics.depth, d.map, d.method))};
  return std::make_unique<study::FlowProblem>(std::move(at), std::vector<int>{study::check_degree(n), n}, ds);
}

template <class F>
double fastest(int repeat, F&& f) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = clk::now();
    f();
    best = std::min(best, std::chrono::duration<double>(clk::now() - t0).count());
  }
  return best;
}

// Index of the eigenvalue nearest to s (-1: none).
int nearest(const std::vector<stability::Eigenpair>& ev, cplx s) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(ev.size()); ++i)
    if (best < 0 || std::abs(ev[i].sigma - s) < std::abs(ev[best].sigma - s)) best = i;
  return best;
}

struct Settings {
  std::vector<Discretization> discs;
  std::vector<int> degrees, cells;
  std::vector<double> k;
  int reference = 32, repeat = 2;
  bool slepc = true;
  double target = 1e-8;
  stability::SlepcSettings st;
};

Settings read_settings(const Context& ctx, const Problem& p) {
  Settings s;
  io::Options o(ctx.comm, "bench_", "Benchmark: speed against accuracy of the depth discretizations");
  const std::string def_map = p.main.model ? column::map_name(p.main.model->column().map()) : "sqrt";
  const auto methods = split(o.string("-methods", "comma-separated column methods: chebyshev, fd2, fd4", "chebyshev,fd2,fd4"));
  const auto maps = split(o.string("-maps", "comma-separated depth maps: linear, sqrt (default: the case's)", def_map));
  s.degrees = resolutions(o.reals("-degrees", "Chebyshev degrees [-]", {8, 12, 16, 20, 24, 28, 40, 48, 64}, io::positive(), 64),
                          "degrees");
  s.cells = resolutions(o.reals("-cells", "fd2/fd4 numbers of cells [-]", {16, 32, 64, 128, 256}, io::positive(), 64), "cells");
  s.k = o.reals("-k", "cross-slope wavenumbers k_y, k_x = 0 [1/d]", {0.1, 0.5, 1.5}, io::wavenumber(1), 64);
  // Not higher: beyond ~32 the round-off of the collocation matrices (the sqrt map's most) costs more
  // than the truncation error gains (docs/numerics.md).
  s.reference = static_cast<int>(o.integer("-reference_degree", "Chebyshev degree of the certified reference (case map)",
                                           32, io::int_in(8, 400)));
  s.repeat = static_cast<int>(o.integer("-repeat", "timed repetitions of each solve (the fastest is kept)", 2, io::int_in(1, 100)));
  s.slepc = o.flag("-slepc", "also time SLEPc shift-and-invert (dense and MUMPS LU, nev and target below) on the same operators", true);
  s.target = o.real("-accuracy", "relative accuracy of the 'fastest to reach' summary [-]", 1e-8, io::positive());
  s.st.nev = static_cast<int>(o.integer("-nev", "SLEPc eigenvalues near the target (0: 8, or n + 8 for model C)", 0, io::int_in(0, 4000)));
  s.st.target = cplx(o.real("-target", "SLEPc shift-and-invert target (real) [sqrt(g/d)]", 0.05, io::any_real()), 0.0);
  o.end();
  s.st.from_options = false;
  try {
    for (const auto& m : maps)
      for (const auto& me : methods) s.discs.push_back({column::parse_method(me), column::parse_map(m)});
  } catch (const std::invalid_argument& e) {
    throw io::InputError(std::string("bench accuracy: ") + e.what());
  }
  return s;
}

std::vector<Row> bench_one(const Problem& p, const Settings& s, Discretization d, int n, const std::vector<cplx>& ref) {
  std::vector<Row> rows;
  const auto pair = pair_problem(p, d, n);
  const auto& lv = pair->ladder().level(1);
  pair->ladder().level(0);
  const stability::Dispersion& disp = pair->dispersion();
  stability::SlepcSettings st = s.st;
  if (st.nev == 0) st.nev = p.physics.kind == model::Kind::compressible ? n + 8 : 8;
  for (std::size_t i = 0; i < s.k.size(); ++i) {
    const double k = s.k[i];
    const double scale = std::abs(ref[i]);
    auto row = [&](Path path) {
      Row r;
      r.disc = d;
      r.n = n;
      r.unknowns = lv.size();
      r.path = path;
      r.k = k;
      return r;
    };
    const double assembly = fastest(s.repeat, [&] { stability::operators(*lv.tangent, 0.0, k); });
    for (Path path : {Path::qz, Path::slepc, Path::slepc_mumps}) {
      if (path != Path::qz && !s.slepc) continue;
      Row r = row(path);
      r.assembly = assembly;
      st.sparse_lu = path == Path::slepc_mumps;
      try {
        std::vector<stability::Eigenpair> ev;
        r.seconds = fastest(s.repeat, [&] {
          const auto op = stability::operators(*lv.tangent, 0.0, k);
          ev = path == Path::qz ? stability::solve_dense_qz(op, false) : stability::solve_slepc(op, st);
        });
        const int j = nearest(ev, ref[i]);
        if (j >= 0) {
          r.error = std::abs(ev[j].sigma - ref[i]) / scale;
          r.rightmost = j == 0;  // both solvers return eigenvalues by decreasing Re σ
        }
        r.verdict = j >= 0 ? "-" : "none found";
      } catch (const std::exception& e) {
        r.verdict = "error";
      }
      rows.push_back(r);
    }
    Row r = row(Path::verdict);
    r.assembly = assembly;
    disp.at(0.0, k);  // first call: the frozen-coefficient criterion is computed and cached per direction
    stability::Point pt;
    r.seconds = fastest(s.repeat, [&] { pt = disp.at(0.0, k); });
    r.error = std::abs(pt.sigma - ref[i]) / scale;
    r.rightmost = pt.converged;
    r.certified = pt.converged && (pt.verdict == stability::Verdict::stable || pt.verdict == stability::Verdict::unstable);
    r.verdict = stability::verdict_name(pt.verdict);
    rows.push_back(r);
  }
  return rows;
}

std::string label(Discretization d) { return column::method_name(d.method) + "/" + column::map_name(d.map); }

void print_rows(const std::vector<Row>& rows, const Settings& s) {
  // One line per discretization, resolution and path: mean time per k, worst error over the k's.
  std::printf("%-16s %5s %7s %-12s %10s %12s %12s %10s %10s\n", "method/map", "n", "N", "path", "ms per k",
              "assembly ms", "max rel.err", "rightmost", "certified");
  for (std::size_t a = 0; a < rows.size();) {
    std::size_t b = a;
    double t = 0, e = 0, as = 0;
    int right = 0, cert = 0;
    while (b < rows.size() && rows[b].n == rows[a].n && rows[b].path == rows[a].path &&
           rows[b].disc.method == rows[a].disc.method && rows[b].disc.map == rows[a].disc.map) {
      t += rows[b].seconds;
      as += rows[b].assembly;
      e = std::isnan(rows[b].error) ? NAN : std::max(e, rows[b].error);
      right += rows[b].rightmost;
      cert += rows[b].certified;
      ++b;
    }
    const int m = static_cast<int>(b - a);
    std::printf("%-16s %5d %7d %-12s %10.3f %12.3f %12.2e %7d/%-2d %7d/%-2d\n", label(rows[a].disc).c_str(), rows[a].n,
                rows[a].unknowns, path_name(rows[a].path), 1e3 * t / m, 1e3 * as / m, e, right, m,
                rows[a].path == Path::verdict ? cert : 0, rows[a].path == Path::verdict ? m : 0);
    a = b;
  }
}

// Rows of one (discretization, n, path) are stored k-fastest; regroup them path-major per block.
std::vector<Row> grouped(std::vector<Row> rows) {
  std::stable_sort(rows.begin(), rows.end(), [](const Row& x, const Row& y) {
    auto key = [](const Row& r) {
      return std::make_tuple(static_cast<int>(r.disc.map), static_cast<int>(r.disc.method), r.n, static_cast<int>(r.path));
    };
    return key(x) < key(y);
  });
  return rows;
}

void print_fastest(const std::vector<Row>& rows, const Settings& s) {
  // Per discretization and path: the cheapest resolution whose error is <= target at every k (and,
  // for the verdict, certified at every k).
  std::printf("\nfastest to a relative error <= %.0e at every k (verdict: also certified at every k):\n", s.target);
  struct Block {
    double seconds = 0;
    bool ok = true;
  };
  std::map<std::tuple<int, int, int, int>, Block> block;  // (map, method, path, n)
  for (const auto& r : rows) {
    auto& b = block[{static_cast<int>(r.disc.map), static_cast<int>(r.disc.method), static_cast<int>(r.path), r.n}];
    b.seconds += r.seconds / s.k.size();
    if (!(r.error <= s.target) || (r.path == Path::verdict && !r.certified)) b.ok = false;
  }
  std::map<std::tuple<int, int, int>, std::pair<double, int>> best;  // (map, method, path) -> time, n
  for (const auto& [key, b] : block) {
    if (!b.ok) continue;
    const auto bk = std::make_tuple(std::get<0>(key), std::get<1>(key), std::get<2>(key));
    if (!best.count(bk) || b.seconds < best[bk].first) best[bk] = {b.seconds, std::get<3>(key)};
  }
  for (const auto& d : s.discs)
    for (Path path : kPaths) {
      const auto bk = std::make_tuple(static_cast<int>(d.map), static_cast<int>(d.method), static_cast<int>(path));
      if (best.count(bk))
        std::printf("  %-16s %-12s n = %4d  %10.3f ms per k\n", label(d).c_str(), path_name(path), best[bk].second,
                    1e3 * best[bk].first);
      else if (path == Path::qz || path == Path::verdict || s.slepc)
        std::printf("  %-16s %-12s not reached at the resolutions tried\n", label(d).c_str(), path_name(path));
    }
}

void write_outputs(const Context& ctx, const Problem& p, const Settings& s, const std::vector<Row>& rows,
                   const std::vector<cplx>& ref, const std::vector<cplx>& ref_check) {
  io::H5File f(ctx.output_path, io::H5File::Mode::create);
  io::write_provenance(f, {ctx.command, ctx.case_file});
  std::vector<long long> method, map, n, unknowns, path, rightmost, certified;
  std::vector<double> k, ms, err, asm_ms;
  for (const auto& r : rows) {
    method.push_back(static_cast<long long>(r.disc.method));
    map.push_back(static_cast<long long>(r.disc.map));
    n.push_back(r.n);
    unknowns.push_back(r.unknowns);
    path.push_back(static_cast<long long>(r.path));
    rightmost.push_back(r.rightmost);
    certified.push_back(r.certified);
    k.push_back(r.k);
    ms.push_back(1e3 * r.seconds);
    asm_ms.push_back(1e3 * r.assembly);
    err.push_back(r.error);
  }
  f.group("/accuracy");
  f.write("/accuracy/method", method, "1", "0 chebyshev, 1 fd2, 2 fd4");
  f.write("/accuracy/map", map, "1", "0 linear, 1 sqrt");
  f.write("/accuracy/n", n, "1", "Chebyshev degree or number of cells");
  f.write("/accuracy/unknowns", unknowns, "1", "size of the eigenproblem");
  f.write("/accuracy/path", path, "1",
          "0 dense QZ, 1 SLEPc shift-invert (dense LU), 2 SLEPc shift-invert (MUMPS), 3 certified verdict (QZ at n and a "
          "check resolution)");
  f.write("/accuracy/k", k, "1/d", "cross-slope wavenumber (k_x = 0)");
  f.write("/accuracy/ms_per_k", ms, "ms", "wall time of one solve at this k (operators included; fastest of the repeats)");
  f.write("/accuracy/assembly_ms", asm_ms, "ms", "wall time of the operators alone at this k (part of ms_per_k)");
  f.write("/accuracy/rel_error", err, "1", "|sigma - sigma_ref| / |sigma_ref| of the eigenvalue nearest to the reference (verdict: of its candidate)");
  f.write("/accuracy/rightmost", rightmost, "1", "1 when the rightmost eigenvalue found is that one (verdict: when it is converged)");
  f.write("/accuracy/certified", certified, "1", "verdict rows: 1 when the verdict logic certified the candidate");
  std::vector<double> rr, ri, dr;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    rr.push_back(ref[i].real());
    ri.push_back(ref[i].imag());
    dr.push_back(std::abs(ref[i] - ref_check[i]) / std::abs(ref[i]));
  }
  f.write("/accuracy/reference_k", s.k, "1/d", "wavenumbers of the reference");
  f.write("/accuracy/reference_growth_rate", rr, "sqrt(g/d)", "Re sigma of the reference");
  f.write("/accuracy/reference_frequency", ri, "sqrt(g/d)", "Im sigma of the reference");
  f.write("/accuracy/reference_drift", dr, "1", "relative distance of the reference to its check resolution");
  f.attr("/accuracy", "model", model::kind_name(p.physics.kind));
  f.attr("/accuracy", "reference_degree", static_cast<long long>(s.reference));
  f.attr("/accuracy", "repeat", static_cast<long long>(s.repeat));
  f.commit();
  if (!ctx.csv_path.empty()) {
    io::Csv csv(ctx.csv_path, {"n", "unknowns", "k", "ms_per_k", "assembly_ms", "rel_error", "rightmost", "certified", "method", "map",
                               "path", "verdict"});
    for (const auto& r : rows)
      csv.row({static_cast<double>(r.n), static_cast<double>(r.unknowns), r.k, 1e3 * r.seconds, 1e3 * r.assembly, r.error,
               r.rightmost ? 1.0 : 0.0, r.certified ? 1.0 : 0.0},
              {column::method_name(r.disc.method), column::map_name(r.disc.map), path_name(r.path), r.verdict});
    csv.commit();
  }
}

int run(Context& ctx) {
  Problem p = read_problem(ctx);
  const Settings s = read_settings(ctx, p);
  ctx.check_options(false);
  if (ctx.help) return 0;

  // The reference: Chebyshev on the case's map at a high degree, certified by the verdict logic.
  const column::Map ref_map = p.main.model->column().map();
  std::unique_ptr<study::FlowProblem> rp;
  try {
    rp = pair_problem(p, {column::Method::chebyshev, ref_map}, s.reference);
  } catch (const std::exception&) {
    // Reported below as the verdict logic reports a level it cannot build: unresolved at every k.
  }
  std::vector<cplx> ref, ref_check;
  for (double k : s.k) {
    stability::Point pt;
    if (rp) pt = rp->dispersion().at(0.0, k);
    else pt.reason = stability::Reason::error;
    if (!pt.converged)
      throw io::NoSolution("bench accuracy: the reference (Chebyshev, degree " + std::to_string(s.reference) +
                           ") is not converged at k = " + io::format_number(k, 6) + " (" + verdict_words(pt) +
                           "); change -bench_reference_degree or -bench_k");
    ref.push_back(pt.sigma);
    ref_check.push_back(pt.sigma_check);
  }

  std::vector<Row> rows;
  for (const auto& d : s.discs)
    for (int n : d.method == column::Method::chebyshev ? s.degrees : s.cells) {
      try {
        const auto r = bench_one(p, s, d, n, ref);
        rows.insert(rows.end(), r.begin(), r.end());
      } catch (const std::exception& e) {
        // A base state that does not solve at this resolution is a measured failure, not an abort.
        std::fprintf(stderr, "bench accuracy: %s n = %d skipped: %s\n", label(d).c_str(), n, e.what());
      }
    }
  rows = grouped(std::move(rows));
  if (ctx.rank != 0) return 0;

  std::printf("bench accuracy: model %s, theta = %.4g deg, h = %.4g d; k_x = 0, k_y =", model::kind_name(p.physics.kind).c_str(),
              p.physics.theta * 180.0 / M_PI, p.physics.depth);
  for (double k : s.k) std::printf(" %g", k);
  std::printf("; one process, fastest of %d repeats\n", s.repeat);
  std::printf("reference: Chebyshev degree %d, %s map, certified by the verdict logic (check degree %d):\n", s.reference,
              column::map_name(ref_map).c_str(), study::check_degree(s.reference));
  for (std::size_t i = 0; i < s.k.size(); ++i)
    std::printf("  k = %-8g sigma = %.14f %+.14fi  (check moves it by %.1e relative)\n", s.k[i], ref[i].real(), ref[i].imag(),
                std::abs(ref[i] - ref_check[i]) / std::abs(ref[i]));
  std::printf("paths: qz = one dense QZ at n; slepc, slepc_mumps = shift-and-invert at target %g (nev %s), dense or MUMPS "
              "LU; verdict = the certified answer, QZ at n and at its check resolution, classified. rightmost: the "
              "rightmost eigenvalue found is the reference mode (verdict: the candidate is converged)\n",
              s.st.target.real(), s.st.nev ? std::to_string(s.st.nev).c_str() : "8, or n + 8 for model C");
  print_rows(rows, s);
  print_fastest(rows, s);
  write_outputs(ctx, p, s, rows, ref, ref_check);
  std::printf("wrote %s%s%s\n", ctx.output_path.c_str(), ctx.csv_path.empty() ? "" : " and ", ctx.csv_path.c_str());
  return 0;
}

const Command reg{"bench accuracy",
                  "benchmark: speed against accuracy of the column methods (chebyshev, fd2, fd4) and solvers (prints, writes a table)",
                  &run, {"flow_", "rheology_", "column_", "base_", "bench_"}, Outputs::h5_csv};

}  // namespace
}  // namespace stripes::apps
