#include "stripes/stability/point_schema.hpp"

#include <stdexcept>

namespace stripes::stability {
namespace {

constexpr VerdictRow kVerdicts[] = {
    {Verdict::stable, "stable"},
    {Verdict::unstable, "unstable"},
    {Verdict::ill_posed, "ill-posed"},
    {Verdict::unresolved, "unresolved"},
};

constexpr ReasonRow kReasons[] = {
    {Reason::none, ""},
    {Reason::not_converged, "the rightmost candidate is not converged at the finest resolution tried"},
    {Reason::grows_with_resolution,
     "the rightmost eigenvalue grows with the resolution although the frozen-coefficient analysis says well-posed"},
    {Reason::no_level, "no base state at a raised degree"},
    {Reason::error, "numerical failure at this point"},
    {Reason::unstable_continuum, "the continuous spectrum reaches Re sigma > 0"},
    {Reason::stable_unconverged,
     "the leading candidate's digits are not converged, but it and everything right of -margin lie further left of Re "
     "sigma = 0 than sign_factor x their error allows to cross"},
    {Reason::frozen_only,
     "the frozen-coefficient analysis says ill-posed in this direction, the column problem shows no growth at the "
     "degrees tried"},
    {Reason::unexplained_right,
     "a certified growing mode, but an unresolved eigenvalue lies right of it: the growth rate is a lower bound"},
    {Reason::tail_grows,
     "the column shows no growth, but the short-wave limit predicts growth at this k (the mode sits on the continuum's "
     "edge)"},
};

double flag(bool b) { return b ? 1.0 : 0.0; }
int integer(double v) { return static_cast<int>(v); }

// Built on first use (the verdict's description is made from its legend): no static-order hazard.
std::span<const PointColumn> columns() {
  static const std::string verdict_codes_ = verdict_codes();
  static const PointColumn cols[] = {
    {"kx", Storage::real, "1/d", "downslope wavenumber k_x", [](const Point& p) { return p.kx; },
     [](Point& p, double v) { p.kx = v; }, nullptr},
    {"k", Storage::real, "1/d", "cross-slope wavenumber k_y", [](const Point& p) { return p.ky; },
     [](Point& p, double v) { p.ky = v; }, nullptr},
    {"growth_rate", Storage::real, "sqrt(g/d)",
     "Re sigma of the converged leading eigenvalue (stable/unstable verdicts); NaN where the verdict rests on no "
     "converged number",
     [](const Point& p) { return reported_sigma(p).real(); }, nullptr, nullptr},
    {"frequency", Storage::real, "sqrt(g/d)", "Im sigma of the same (NaN likewise)",
     [](const Point& p) { return reported_sigma(p).imag(); }, nullptr, nullptr},
    {"candidate_re", Storage::real, "sqrt(g/d)",
     "Re sigma of the leading candidate the verdict was decided on (converged or not)",
     [](const Point& p) { return p.sigma.real(); }, [](Point& p, double v) { p.sigma.real(v); }, nullptr},
    {"candidate_im", Storage::real, "sqrt(g/d)", "Im sigma of the leading candidate",
     [](const Point& p) { return p.sigma.imag(); }, [](Point& p, double v) { p.sigma.imag(v); }, nullptr},
    {"growth_rate_check", Storage::real, "sqrt(g/d)", "Re sigma of the candidate's partner at the check degree",
     [](const Point& p) { return p.sigma_check.real(); }, [](Point& p, double v) { p.sigma_check.real(v); }, nullptr},
    {"frequency_check", Storage::real, "sqrt(g/d)", "Im sigma of the candidate's partner at the check degree",
     [](const Point& p) { return p.sigma_check.imag(); }, [](Point& p, double v) { p.sigma_check.imag(v); }, nullptr},
    {"converged", Storage::flag, "1",
     "1 when the leading candidate is a physical eigenvalue whose digits agree to agree_tol between two non-nested "
     "resolutions",
     [](const Point& p) { return flag(p.converged); }, [](Point& p, double v) { p.converged = v > 0.5; }, nullptr},
    {"physical", Storage::flag, "1",
     "1 when the leading candidate is a physical eigenvalue (isolated, followed over non-nested resolutions): "
     "growth_rate reports it",
     [](const Point& p) { return flag(p.physical); }, [](Point& p, double v) { p.physical = v > 0.5; }, nullptr},
    {"error", Storage::real, "sqrt(g/d)",
     "estimated |sigma - sigma_exact| of the candidate (drift over the non-nested resolutions, spectrum.hpp)",
     [](const Point& p) { return p.error; }, [](Point& p, double v) { p.error = v; }, nullptr},
    {"sign", Storage::integer, "1",
     "certified sign of the verdict: +1 a growing mode with Re sigma > sign_factor x error, -1 everything left of 0 by "
     "sign_factor x error, 0 not certified",
     [](const Point& p) { return static_cast<double>(p.sign); }, [](Point& p, double v) { p.sign = integer(v); },
     nullptr},
    {"verdict", Storage::integer, "1", verdict_codes_.c_str(),
     [](const Point& p) { return static_cast<double>(p.verdict); },
     [](Point& p, double v) { p.verdict = static_cast<Verdict>(integer(v)); },
     [](const Point& p) { return verdict_name(p.verdict); }},
    // Short labels of reason_legend()'s codes (that table holds the long texts the notes print).
    {"reason", Storage::integer, "1",
     "0 none, 1 not converged, 2 grows with resolution (criterion: well-posed), 3 no base state at a raised degree, "
     "4 numerical failure, 5 unstable continuous spectrum, 6 stable with an unconverged candidate, "
     "7 frozen-coefficient analysis says ill-posed but the column problem shows no growth, "
     "8 unstable but an unresolved eigenvalue lies right of the reported mode, "
     "9 the column shows no growth but the short-wave limit predicts it",
     [](const Point& p) { return static_cast<double>(p.reason); },
     [](Point& p, double v) { p.reason = static_cast<Reason>(integer(v)); }, nullptr},
    {"degree", Storage::integer, "1", "column degree of the verdict",
     [](const Point& p) { return static_cast<double>(p.degree); }, [](Point& p, double v) { p.degree = integer(v); },
     nullptr},
    {"check_degree", Storage::integer, "1", "the non-nested degree it was checked against",
     [](const Point& p) { return static_cast<double>(p.check_degree); },
     [](Point& p, double v) { p.check_degree = integer(v); }, nullptr},
    {"layer", Storage::real, "d",
     "delta of the layer-map ladder the digits come from (a certified growing mode whose digits converged only "
     "there, -<command>_follow); 0: the main ladder, the verdict's own",
     [](const Point& p) { return p.layer; }, [](Point& p, double v) { p.layer = v; }, nullptr},
    {"candidates", Storage::integer, "1", "finite eigenvalues at degree",
     [](const Point& p) { return static_cast<double>(p.candidates); },
     [](Point& p, double v) { p.candidates = integer(v); }, nullptr},
    {"continuum", Storage::integer, "1", "of which classified continuum",
     [](const Point& p) { return static_cast<double>(p.continuum); },
     [](Point& p, double v) { p.continuum = integer(v); }, nullptr},
    {"band_min", Storage::real, "sqrt(g/d)", "smallest Re sigma of the continuous spectrum (NaN: none)",
     [](const Point& p) { return p.band_min; }, [](Point& p, double v) { p.band_min = v; }, nullptr},
    {"band_max", Storage::real, "sqrt(g/d)", "largest Re sigma of the continuous spectrum (NaN: none)",
     [](const Point& p) { return p.band_max; }, [](Point& p, double v) { p.band_max = v; }, nullptr},
    {"rightmost_first", Storage::real, "sqrt(g/d)", "Re sigma of the rightmost candidate at the first pair of degrees",
     [](const Point& p) { return p.rightmost_first; }, [](Point& p, double v) { p.rightmost_first = v; }, nullptr},
  };
  return cols;
}

constexpr std::string_view kDispersionH5[] = {
    "k",         "growth_rate", "frequency", "candidate_re", "candidate_im", "growth_rate_check", "frequency_check",
    "converged", "physical",    "error",     "sign",         "verdict",      "reason",            "degree",
    "check_degree", "layer"};
constexpr std::string_view kDispersionCsv[] = {"k",            "growth_rate",  "frequency", "converged",
                                               "degree",       "check_degree", "candidate_re", "candidate_im",
                                               "error",        "sign",         "layer",        "verdict"};

}  // namespace

std::span<const VerdictRow> verdict_legend() { return kVerdicts; }
std::span<const ReasonRow> reason_legend() { return kReasons; }

std::string verdict_name(Verdict v) {
  const auto i = static_cast<std::size_t>(v);
  return i < std::size(kVerdicts) ? kVerdicts[i].name : "?";
}

std::string reason_text(Reason r) {
  const auto i = static_cast<std::size_t>(r);
  return i < std::size(kReasons) ? kReasons[i].text : "?";
}

std::string verdict_codes() {
  std::string s;
  for (const auto& row : kVerdicts)
    s += (s.empty() ? "" : ", ") + std::to_string(static_cast<int>(row.value)) + " " + row.name;
  return s;
}

std::span<const PointColumn> point_columns() { return columns(); }

const PointColumn& point_column(std::string_view name) {
  for (const auto& c : columns())
    if (name == c.name) return c;
  throw std::out_of_range("no Point column '" + std::string(name) + "'");
}

std::span<const std::string_view> dispersion_h5_columns() { return kDispersionH5; }
std::span<const std::string_view> dispersion_csv_columns() { return kDispersionCsv; }

}  // namespace stripes::stability
