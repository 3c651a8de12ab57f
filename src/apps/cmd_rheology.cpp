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

int run(Context& ctx) {
  const model::Kind kind = model::read_kind(ctx.comm);
  if (kind == model::Kind::newtonian)
    throw io::InputError("option -flow_model: value 'N' has no friction law mu(I); expected I or C for `stripes rheology`");
  const rheology::Rheology r = io::read_rheology(ctx.comm, kind, true);
  const auto range = r.friction->valid_range();
  io::Options o(ctx.comm, "rheology_", "Rheology table");
  const double lo_def = range.lo > 0 ? range.lo : 1e-3;
  const double hi_def = std::isinf(range.hi) ? 2.0 : range.hi;
  const double Imin = o.real("-I_min", "smallest I of the table [-]", lo_def, io::positive());
  const double Imax = o.real("-I_max", "largest I of the table [-]", hi_def, io::positive());
  const PetscInt num = o.integer("-I_num", "number of I values", 25, io::int_in(2, 100000));
  const std::string spacing = o.choice("-I_spacing", "I-grid spacing", {"log", "linear"}, "log");
  o.end();
  if (!(Imax > Imin))
    throw io::InputError("options -rheology_I_min/-rheology_I_max: values '" + std::to_string(Imin) + "', '" +
                         std::to_string(Imax) + "' are not ordered; expected I_min < I_max");
  // a table law is defined on its table only: refuse a range past its ends before any work
  for (const rheology::Interval& v : {range, r.dilatancy ? r.dilatancy->valid_range() : range})
    if (Imin < v.lo || Imax > v.hi)
      throw io::InputError("options -rheology_I_min/-rheology_I_max: range [" + io::format_number(Imin, 6) + ", " +
                           io::format_number(Imax, 6) + "] reaches beyond the laws' valid range [" +
                           io::format_number(v.lo, 6) + ", " + io::format_number(v.hi, 6) + "]; expected a range inside it");
  ctx.check_options(false);
  if (ctx.help) return 0;

  const auto& mu = *r.friction;
  const bool comp = kind == model::Kind::compressible;
  const double mu_b = r.mu_b;
  auto barker = [&](double I) { return rheology::barker2015_margin(mu.mu(I), rheology::nu(mu, I)); };
  auto heyman = [&](double I) { return rheology::heyman2017_margin(mu.mu(I), rheology::nu(mu, I), mu_b); };
  const rheology::Interval search = criterion_search(mu);
  const auto wb = rheology::wellposed_windows(barker, search);
  const auto wh = comp ? rheology::wellposed_windows(heyman, search) : std::vector<rheology::Interval>{};
  const auto turn = rheology::turnovers(mu);

  const std::vector<double> I = spaced_grid(Imin, Imax, static_cast<int>(num), spacing == "log");
  std::vector<double> m(num), dm(num), nu(num), ph(num), mb(num), mh(num);
  for (PetscInt i = 0; i < num; ++i) {
    m[i] = mu.mu(I[i]);
    dm[i] = mu.dmu(I[i]);
    nu[i] = rheology::nu(mu, I[i]);
    ph[i] = r.dilatancy ? r.dilatancy->phi(I[i]) : NAN;
    mb[i] = barker(I[i]);
    mh[i] = comp ? heyman(I[i]) : NAN;
  }
  if (ctx.rank != 0) return 0;
  std::printf("friction law: %s\n", mu.describe().c_str());
  if (r.dilatancy) std::printf("dilatancy law: %s\n", r.dilatancy->describe().c_str());
  std::printf("%12s %12s %12s %10s %10s %12s %10s", "I", "mu", "mu'", "Phi", "nu", "Barker2015", "");
  if (comp) std::printf(" %12s %16s", "Heyman2017", "");
  std::printf("\n");
  for (PetscInt i = 0; i < num; ++i) {
    std::printf("%12.5e %12.6f %12.5e %10.5f %10.5f %12.4e %10s", I[i], m[i], dm[i], ph[i], nu[i], mb[i],
                mb[i] > 0 ? "well-posed" : "ill-posed");
    if (comp) std::printf(" %12.4e %16s", mh[i], mh[i] > 0 ? "well-posed" : "not shown w.-p.");
    std::printf("\n");
  }
  for (double t : turn) std::printf("turnover of mu(I): I = %.10g, mu = %.10g\n", t, mu.mu(t));
  for (const auto& b : rheology::branches(mu))
    std::printf("branch: %.10g < I < %.10g, mu' %s 0\n", b.range.lo, b.range.hi, b.slope_sign > 0 ? ">" : "<");
  std::printf("criterion: Barker et al., JFM 779, 794 (2015), incompressible mu(I), searched over [%g, %g]\n", search.lo,
              search.hi);
  std::printf("well-posed: %s\n", windows_text(wb).c_str());
  if (comp) {
    std::printf("criterion: Heyman et al., JFM 830, 553 (2017), compressible, mu_b = %g (sufficient condition)\n", mu_b);
    std::printf("well-posed (compressible): %s\n", windows_text(wh).c_str());
  }

  io::H5File f(ctx.output_path, io::H5File::Mode::create);
  io::write_provenance(f, {ctx.command, ctx.case_file});
  f.group("/rheology");
  f.write("/rheology/I", I, "1", "inertial number");
  f.write("/rheology/mu", m, "1", "effective friction mu(I)");
  f.write("/rheology/dmu", dm, "1", "mu'(I)");
  f.write("/rheology/nu", nu, "1", "nu = I mu'/mu");
  if (r.dilatancy) f.write("/rheology/phi", ph, "1", "volume fraction Phi(I)");
  f.write("/rheology/barker2015_margin", mb, "1", "-C of Barker et al. 2015: > 0 well-posed");
  if (comp) f.write("/rheology/heyman2017_margin", mh, "1", "mu_b - (1 - 7 mu/6): > 0 well-posed (sufficient)");
  std::vector<double> flat;
  for (const auto& w : wb) {
    flat.push_back(w.lo);
    flat.push_back(w.hi);
  }
  f.write("/rheology/windows_barker2015", flat, "1", "well-posed windows (lo, hi) pairs", flat.size() / 2, 2);
  f.attr("/rheology", "friction_law", mu.describe());
  f.attr("/rheology", "mu_b", mu_b);
  f.commit();
  if (!ctx.csv_path.empty()) {
    io::Csv csv(ctx.csv_path, {"I", "mu", "dmu", "phi", "nu", "barker2015_margin"});
    for (PetscInt i = 0; i < num; ++i) csv.row({I[i], m[i], dm[i], ph[i], nu[i], mb[i]});
    csv.commit();
  }
  std::printf("wrote %s\n", ctx.output_path.c_str());
  return 0;
}

const Command reg{"rheology", "mu(I), Phi(I), nu and the well-posedness of the case's rheology", &run, {"rheology_"}, Outputs::h5_csv};

}  // namespace
}  // namespace stripes::apps
