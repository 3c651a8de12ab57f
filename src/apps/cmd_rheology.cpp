// stripes rheology <case>: μ(I), Φ(I), ν = Iμ'/μ and the published well-posedness verdicts on an
// I-grid, and the well-posed window(s).
#include <cmath>
#include <cstdio>

#include "command.hpp"
#include "sweep.hpp"
#include "wellposedness.hpp"
#include "stripes/io/csv.hpp"
#include "stripes/io/h5.hpp"
#include "stripes/io/options.hpp"
#include "stripes/io/rheology.hpp"
#include "stripes/model/options.hpp"
#include "stripes/rheology/wellposed.hpp"

namespace stripes::apps {
namespace {

struct TableSettings {
  double Imin, Imax;
  PetscInt num;
  std::string spacing;
};

// The I-grid, refused where it is empty or reaches past the laws' valid range.
TableSettings read_table(Context& ctx, const rheology::Rheology& r) {
  const auto range = r.friction->valid_range();
  io::Options o(ctx.comm, "rheology_", "Rheology table");
  const double lo_def = range.lo > 0 ? range.lo : 1e-3;
  const double hi_def = std::isinf(range.hi) ? 2.0 : range.hi;
  TableSettings t;
  t.Imin = o.real("-I_min", "smallest I of the table [-]", lo_def, io::positive());
  t.Imax = o.real("-I_max", "largest I of the table [-]", hi_def, io::positive());
  t.num = o.integer("-I_num", "number of I values", 25, io::int_in(2, 100000));
  t.spacing = o.choice("-I_spacing", "I-grid spacing", {"log", "linear"}, "log");
  o.end();
  const double Imin = t.Imin, Imax = t.Imax;
  if (!(Imax > Imin))
    throw io::InputError("options -rheology_I_min/-rheology_I_max: values '" + std::to_string(Imin) + "', '" +
                         std::to_string(Imax) + "' are not ordered; expected I_min < I_max");
  // a table law is defined on its table only: refuse a range past its ends before any work
  for (const rheology::Interval& v : {range, r.dilatancy ? r.dilatancy->valid_range() : range})
    if (Imin < v.lo || Imax > v.hi)
      throw io::InputError("options -rheology_I_min/-rheology_I_max: range [" + io::format_number(Imin, 6) + ", " +
                           io::format_number(Imax, 6) + "] reaches beyond the laws' valid range [" +
                           io::format_number(v.lo, 6) + ", " + io::format_number(v.hi, 6) + "]; expected a range inside it");
  return t;
}

// The laws on the grid, their well-posedness margins and windows.
struct Table {
  bool comp = false;
  rheology::Interval search;
  std::vector<rheology::Interval> wb, wh;  // well-posed windows: Barker 2015, Heyman 2017 (model C)
  std::vector<double> turn;
  std::vector<double> I, m, dm, nu, ph, mb, mh;
};

Table tabulate(const rheology::Rheology& r, bool comp, const TableSettings& t) {
  const auto& mu = *r.friction;
  const double mu_b = r.mu_b;
  auto barker = [&](double I) { return rheology::barker2015_margin(mu.mu(I), rheology::nu(mu, I)); };
  auto heyman = [&](double I) { return rheology::heyman2017_margin(mu.mu(I), rheology::nu(mu, I), mu_b); };
  Table tb;
  tb.comp = comp;
  tb.search = criterion_search(mu);
  tb.wb = rheology::wellposed_windows(barker, tb.search);
  tb.wh = comp ? rheology::wellposed_windows(heyman, tb.search) : std::vector<rheology::Interval>{};
  tb.turn = rheology::turnovers(mu);
  const PetscInt num = t.num;
  tb.I = spaced_grid(t.Imin, t.Imax, static_cast<int>(num), t.spacing == "log");
  tb.m.resize(num), tb.dm.resize(num), tb.nu.resize(num), tb.ph.resize(num), tb.mb.resize(num), tb.mh.resize(num);
  for (PetscInt i = 0; i < num; ++i) {
    const double I = tb.I[i];
    tb.m[i] = mu.mu(I);
    tb.dm[i] = mu.dmu(I);
    tb.nu[i] = rheology::nu(mu, I);
    tb.ph[i] = r.dilatancy ? r.dilatancy->phi(I) : NAN;
    tb.mb[i] = barker(I);
    tb.mh[i] = comp ? heyman(I) : NAN;
  }
  return tb;
}

void print_table(const rheology::Rheology& r, const Table& tb) {
  const auto& mu = *r.friction;
  const bool comp = tb.comp;
  std::printf("friction law: %s\n", mu.describe().c_str());
  if (r.dilatancy) std::printf("dilatancy law: %s\n", r.dilatancy->describe().c_str());
  std::printf("%12s %12s %12s %10s %10s %12s %10s", "I", "mu", "mu'", "Phi", "nu", "Barker2015", "");
  if (comp) std::printf(" %12s %16s", "Heyman2017", "");
  std::printf("\n");
  for (std::size_t i = 0; i < tb.I.size(); ++i) {
    std::printf("%12.5e %12.6f %12.5e %10.5f %10.5f %12.4e %10s", tb.I[i], tb.m[i], tb.dm[i], tb.ph[i], tb.nu[i], tb.mb[i],
                tb.mb[i] > 0 ? "well-posed" : "ill-posed");
    if (comp) std::printf(" %12.4e %16s", tb.mh[i], tb.mh[i] > 0 ? "well-posed" : "not shown w.-p.");
    std::printf("\n");
  }
  for (double t : tb.turn) std::printf("turnover of mu(I): I = %.10g, mu = %.10g\n", t, mu.mu(t));
  for (const auto& b : rheology::branches(mu))
    std::printf("branch: %.10g < I < %.10g, mu' %s 0\n", b.range.lo, b.range.hi, b.slope_sign > 0 ? ">" : "<");
  std::printf("criterion: Barker et al., JFM 779, 794 (2015), incompressible mu(I), searched over [%g, %g]\n", tb.search.lo,
              tb.search.hi);
  std::printf("well-posed: %s\n", windows_text(tb.wb).c_str());
  if (comp) {
    std::printf("criterion: Heyman et al., JFM 830, 553 (2017), compressible, mu_b = %g (sufficient condition)\n", r.mu_b);
    std::printf("well-posed (compressible): %s\n", windows_text(tb.wh).c_str());
  }
}

void write_h5(const Context& ctx, const rheology::Rheology& r, const Table& tb) {
  io::H5File f(ctx.output_path, io::H5File::Mode::create);
  io::write_provenance(f, {ctx.command, ctx.case_file});
  f.group("/rheology");
  f.write("/rheology/I", tb.I, "1", "inertial number");
  f.write("/rheology/mu", tb.m, "1", "effective friction mu(I)");
  f.write("/rheology/dmu", tb.dm, "1", "mu'(I)");
  f.write("/rheology/nu", tb.nu, "1", "nu = I mu'/mu");
  if (r.dilatancy) f.write("/rheology/phi", tb.ph, "1", "volume fraction Phi(I)");
  f.write("/rheology/barker2015_margin", tb.mb, "1", "-C of Barker et al. 2015: > 0 well-posed");
  if (tb.comp) f.write("/rheology/heyman2017_margin", tb.mh, "1", "mu_b - (1 - 7 mu/6): > 0 well-posed (sufficient)");
  std::vector<double> flat;
  for (const auto& w : tb.wb) {
    flat.push_back(w.lo);
    flat.push_back(w.hi);
  }
  f.write("/rheology/windows_barker2015", flat, "1", "well-posed windows (lo, hi) pairs", flat.size() / 2, 2);
  f.attr("/rheology", "friction_law", r.friction->describe());
  f.attr("/rheology", "mu_b", r.mu_b);
  f.commit();
}

void write_csv(const std::string& path, const Table& tb) {
  io::Csv csv(path, {"I", "mu", "dmu", "phi", "nu", "barker2015_margin"});
  for (std::size_t i = 0; i < tb.I.size(); ++i) csv.row({tb.I[i], tb.m[i], tb.dm[i], tb.ph[i], tb.nu[i], tb.mb[i]});
  csv.commit();
}

int run(Context& ctx) {
  const model::Kind kind = model::read_kind(ctx.comm);
  if (kind == model::Kind::newtonian)
    throw io::InputError("option -flow_model: value 'N' has no friction law mu(I); expected I or C for `stripes rheology`");
  const rheology::Rheology r = io::read_rheology(ctx.comm, kind, true);
  const TableSettings t = read_table(ctx, r);
  ctx.check_options(false);
  if (ctx.help) return 0;
  const Table tb = tabulate(r, kind == model::Kind::compressible, t);
  if (ctx.rank != 0) return 0;
  print_table(r, tb);
  write_h5(ctx, r, tb);
  if (!ctx.csv_path.empty()) write_csv(ctx.csv_path, tb);
  std::printf("wrote %s\n", ctx.output_path.c_str());
  return 0;
}

const Command reg{"rheology", "mu(I), Phi(I), nu and the well-posedness of the case's rheology", &run, {"rheology_"}, Outputs::h5_csv};

}  // namespace
}  // namespace stripes::apps
