// The classification and the verdict logic on spectra given by hand (spectrum.hpp, dispersion.hpp):
// every rule of `classify` and every reason `decide` can give, produced by the logic itself. The
// inputs are eigenvalues measured by `stripes spectrum` on jop2006 model C (Φ = 0.65 − 0.3 I,
// μ_b = 0, h = 20), trimmed to the few nearest Re σ = 0, plus deep members that set the spacing.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stripes/stability/dispersion.hpp"

namespace stripes {
namespace {

using stability::Class;
using stability::Reason;
using stability::Verdict;
using cplx = std::complex<double>;

stability::Finite finite(std::vector<cplx> s) {
  stability::Finite f;
  f.size = static_cast<int>(s.size());
  f.sigma = std::move(s);
  return f;
}

// The continuous spectrum at k_x = 0: real, from lo to hi (hi = 0 without P₀).
stability::Band band(double lo, double hi = 0.0) {
  stability::Band b;
  for (int i = 0; i <= 200; ++i) b.curve.emplace_back(lo + (hi - lo) * i / 200.0, 0.0);
  b.re_min = lo, b.re_max = hi;
  return b;
}

const stability::Eigen1& at(const stability::Spectrum& sp, cplx s) {
  for (const auto& e : sp.eig)
    if (std::abs(e.sigma - s) <= 1e-15) return e;
  throw std::runtime_error("no such eigenvalue");
}

// 29.78°, k = 1.5: the stripe mode (exact +1.00651e-3) converges from above while the band edge's
// eigenvalue approaches 0 like n^-3 — the pair the old edge rule merged into the continuum.
const std::vector<cplx> L52 = {1.10685527635364e-03, 6.30761128409115e-04, -8.78499711677088e-04, -2.81279929691880e-03};
const std::vector<cplx> L67 = {1.01246084771323e-03, 3.40985310606253e-04, -5.64426347500431e-04, -1.64567177541161e-03};
const std::vector<cplx> L84 = {1.00696067023208e-03, 1.73618346522079e-04, -3.72949632505418e-04, -1.02491548000376e-03};
const std::vector<cplx> L107 = {1.00652862887296e-03, 8.12017705014305e-05, -2.35074365152273e-04, -6.21315059073951e-04};

TEST(Classify, GrowingModeBesideTheBandEdgeIsNeverContinuum) {
  const stability::ClassifySettings cs;
  const auto b = band(-0.458878);
  // Two resolutions only: nothing near 0 can be explained yet.
  const auto two = stability::classify(finite(L67), finite(L52), b, cs);
  EXPECT_EQ(at(two, L67[0]).cls, Class::unresolved);
  EXPECT_EQ(at(two, L67[1]).cls, Class::unresolved);
  EXPECT_EQ(two.older_degree, 0);
  // Three: the edge eigenvalue (1.7e-4) approaches the band, its Aitken limit on it: continuum; the
  // mode (1.00696e-3) approaches a limit 1e-3 away from it: not continuum, not yet isolated at the
  // previous step: unresolved.
  const stability::Finite f52 = finite(L52);
  const auto three = stability::classify(finite(L84), finite(L67), &f52, b, cs);
  EXPECT_EQ(at(three, L84[1]).cls, Class::continuum);
  EXPECT_EQ(at(three, L84[0]).cls, Class::unresolved);
  EXPECT_EQ(three.leading(), 0);
  // One level up it is isolated at both steps: physical, with an error of the size of its last
  // step (4.3e-7) and digits not converged to 1e-6 relative.
  const stability::Finite f67 = finite(L67);
  const auto top = stability::classify(finite(L107), finite(L84), &f67, b, cs);
  const auto& m = at(top, L107[0]);
  EXPECT_EQ(m.cls, Class::physical);
  EXPECT_FALSE(m.converged);
  EXPECT_NEAR(m.error, std::abs(L107[0] - L84[0]), 1e-12);
  EXPECT_EQ(at(top, L107[1]).cls, Class::continuum);
  // The exact value lies within the error estimate.
  EXPECT_LT(std::abs(m.sigma.real() - 1.00651e-3), m.error);

  const auto d = stability::decide(top, stability::DispersionSettings{});
  EXPECT_EQ(d.verdict, Verdict::unstable);
  EXPECT_EQ(d.reason, Reason::none);
  EXPECT_EQ(d.sign, +1);
  EXPECT_EQ(d.report, top.rightmost_physical());
  EXPECT_FALSE(d.done);  // the ladder climbs on for the digits
  // At 84 the sign is not yet certified: the mode is unresolved and Re σ − 10 × error < 0 < Re σ.
  const auto d84 = stability::decide(three, stability::DispersionSettings{});
  EXPECT_EQ(d84.verdict, Verdict::unresolved);
  EXPECT_EQ(d84.reason, Reason::not_converged);
  EXPECT_EQ(d84.sign, 0);
}

TEST(Classify, OscillatoryModeBesideTheBandIsClassifiedByItsDrift) {
  // 30°, k = 0.12: −8.908e-5 ± 0.03425i, converged, within 0.1 × the band's extent of it (the old
  // window called it continuum), next to a real band member at −1.3e-4 that moves like one.
  const cplx m32(-8.90830956896809e-05, 3.42514556972032e-02), m41(-8.90807826033651e-05, 3.42514532240455e-02),
      m52(-8.90809509739513e-05, 3.42514534665222e-02);
  auto level = [](cplx m, std::vector<cplx> members) {
    members.push_back(m);
    members.push_back(std::conj(m));
    return finite(members);
  };
  const auto f32 = level(m32, {-2.06753689358883e-04, -2.14584749426206e-03, -5.87213558921001e-03});
  const auto f41 = level(m41, {-1.29947765144292e-04, -1.30532055113035e-03, -3.59282991386444e-03});
  const auto f52 = level(m52, {-8.26976036124146e-05, -8.10809686166535e-04, -2.23859473524311e-03});
  stability::ClassifySettings cs;
  cs.agree_tol = 1e-12;  // digits refused: the drift alone must classify it
  const auto sp = stability::classify(f52, f41, &f32, band(-0.393849), cs);
  EXPECT_EQ(at(sp, m52).cls, Class::physical);
  EXPECT_EQ(at(sp, std::conj(m52)).cls, Class::physical);
  EXPECT_EQ(at(sp, cplx(-8.26976036124146e-05)).cls, Class::continuum);
  const auto d = stability::decide(sp, stability::DispersionSettings{});
  EXPECT_EQ(d.verdict, Verdict::stable);
  EXPECT_EQ(d.sign, -1);
  ASSERT_GE(d.report, 0);
  EXPECT_NEAR(std::abs(sp.eig[d.report].sigma.imag()), 0.0342514534665222, 1e-15);
  EXPECT_EQ(d.reason, Reason::stable_unconverged);  // digits refused by the agree_tol above
}

TEST(Decide, EveryReasonTheSpectrumAlonePicks) {
  const stability::DispersionSettings ds;
  const stability::ClassifySettings cs;
  const auto b = band(-0.5);
  // none, stable: a converged physical mode at −0.2 (digits), deep band members.
  {
    const auto sp = stability::classify(finite({-0.2, -0.31, -0.42}), finite({-0.2 + 1e-9, -0.36, -0.47}), b, cs);
    const auto d = stability::decide(sp, ds);
    EXPECT_EQ(d.verdict, Verdict::stable);
    EXPECT_EQ(d.reason, Reason::none);
    EXPECT_TRUE(d.done);
  }
  // unstable_continuum: the band itself reaches Re σ > 0 (a falling μ(I) branch, ν < 0).
  {
    const auto sp = stability::classify(finite({0.01, -0.2}), finite({0.02, -0.2 + 1e-9}), band(-0.3, 0.05), cs);
    const auto d = stability::decide(sp, ds);
    EXPECT_EQ(d.verdict, Verdict::unstable);
    EXPECT_EQ(d.reason, Reason::unstable_continuum);
    EXPECT_EQ(d.sign, +1);
  }
  // unexplained_right: a converged growing mode at +0.05, and right of it an eigenvalue that moves
  // by 0.1 between resolutions (model I: no band to explain it).
  {
    const stability::Band none;
    const auto sp = stability::classify(finite({0.3, 0.05, -1.0}), finite({0.2, 0.05 + 1e-10, -1.0 + 1e-10}), none, cs);
    const auto d = stability::decide(sp, ds);
    EXPECT_EQ(d.verdict, Verdict::unstable);
    EXPECT_EQ(d.reason, Reason::unexplained_right);
    EXPECT_EQ(sp.eig[d.report].sigma, cplx(0.05));
    EXPECT_FALSE(d.done);
  }
  // not_converged: a candidate at −1e-4 that moves by 5e-5: its sign is not certain.
  {
    const stability::Band none;
    const auto sp = stability::classify(finite({-1e-4, -1.0}), finite({-1.5e-4, -1.0 + 1e-10}), none, cs);
    const auto d = stability::decide(sp, ds);
    EXPECT_EQ(d.verdict, Verdict::unresolved);
    EXPECT_EQ(d.reason, Reason::not_converged);
    EXPECT_EQ(d.sign, 0);
  }
  // stable_unconverged: the candidate moves by 1e-2 but lies at −1.43 (10 × 1e-2 cannot reach 0).
  {
    const stability::Band none;
    const auto sp = stability::classify(finite({-0.43 - 1.0, -2.0}), finite({-0.44 - 1.0, -2.0 + 1e-10}), none, cs);
    stability::DispersionSettings wide = ds;
    wide.window = 10.0;
    const auto d = stability::decide(sp, wide);
    EXPECT_EQ(d.verdict, Verdict::stable);
    EXPECT_EQ(d.reason, Reason::stable_unconverged);
    EXPECT_EQ(d.sign, -1);
    // Beyond the window nothing is examined: the same candidate moving by 0.2 blocks only inside it.
    const auto sp2 = stability::classify(finite({-1.43, -2.0}), finite({-1.63, -2.0 + 1e-10}), none, cs);
    EXPECT_EQ(stability::decide(sp2, wide).verdict, Verdict::unresolved);
    EXPECT_EQ(stability::decide(sp2, ds).verdict, Verdict::stable);
  }
}

TEST(Classify, BandMemberHeadingOutOfTheBandIsNotExplained) {
  // A sequence inside the band within `margin` of 0, rising with contracting steps towards +1e-4
  // (what an under-resolved growing mode looks like at low degree): not continuum. The same
  // positions falling towards the band's interior: continuum.
  const stability::ClassifySettings cs;
  const auto b = band(-0.5);
  const std::vector<cplx> deep = {-0.05, -0.1, -0.2};
  // With a neighbour 6e-4 … 8e-4 away, steps of 2e-4 … 5e-4 are not isolated ones (Boyd).
  auto with = [&](double x, double y = NAN) {
    std::vector<cplx> v = deep;
    v.push_back(x);
    if (std::isfinite(y)) v.push_back(y);
    return finite(v);
  };
  const auto a = with(-7e-4, -1.5e-3), m = with(-2e-4, -1.0e-3), f = with(0.0, -6e-4);
  const auto rising = stability::classify(f, m, &a, b, cs);
  EXPECT_GT(at(rising, 0.0).drift, cs.drift_tol * at(rising, 0.0).spacing);  // not isolated: the movement rule decides
  EXPECT_EQ(at(rising, 0.0).cls, Class::unresolved);
  // The same three positions with a step ratio above ½ (slow, no trustworthy limit): a member.
  const auto slow = stability::classify(with(0.0, -6e-4), with(-2.5e-4, -1.0e-3), &a, b, cs);
  EXPECT_EQ(at(slow, 0.0).cls, Class::continuum);
  const auto falling = stability::classify(a, m, &f, b, cs);
  EXPECT_EQ(at(falling, -7e-4).cls, Class::continuum);
  // Far left of −margin a member is continuum at once, with two resolutions.
  const auto two = stability::classify(with(-0.03), with(-0.031), b, cs);
  EXPECT_EQ(at(two, -0.03).cls, Class::continuum);
}

// A sign is shown only by a sequence that stays on its side of 0: the linear map at 29.758314°, k = 1
// (measured: −5.634e-4, +1.3856e-4, +1.4656e-4 at degrees 25, 32, 41; then +2.2e-5, −1.09e-4, …,
// −3.09e-4 at 52 … 134). The last step, 8e-6 against 7e-4 before it, looked like fast convergence and
// certified growth; the crossing between 25 and 32 now withholds the sign. The same values with the
// coarsest one positive keep their certificate.
TEST(Decide, ASignNeedsTheSameSideAtEveryResolution) {
  const stability::ClassifySettings cs;
  const stability::Band none;
  const std::vector<cplx> deep = {-0.5, -1.2};
  auto spectrum = [&](double s25) {
    auto with = [&](double x) {
      std::vector<cplx> v = deep;
      v.push_back(x);
      return finite(v);
    };
    const auto older = with(s25);
    return stability::classify(with(1.4656e-4), with(1.3856e-4), &older, none, cs);
  };
  const auto crossing = spectrum(-5.634e-4);
  ASSERT_EQ(at(crossing, 1.4656e-4).cls, Class::physical);
  EXPECT_GT(1.4656e-4, 10 * at(crossing, 1.4656e-4).error);  // the margin alone would certify it
  const auto d = stability::decide(crossing, stability::DispersionSettings{});
  EXPECT_EQ(d.sign, 0);
  EXPECT_EQ(d.verdict, Verdict::unresolved);
  const auto kept = stability::decide(spectrum(+0.5e-4), stability::DispersionSettings{});
  EXPECT_EQ(kept.sign, +1);
  EXPECT_EQ(kept.verdict, Verdict::unstable);
  // and for `stable`: a negative candidate whose coarsest value was positive shows no sign either
  const auto pos25 = finite({5.634e-4, -0.5 + 2e-10});
  const auto neg = stability::classify(finite({-1.4656e-4, -0.5}), finite({-1.3856e-4, -0.5 + 1e-10}), &pos25, none, cs);
  EXPECT_EQ(stability::decide(neg, stability::DispersionSettings{}).sign, 0);
}

TEST(Aitken, LimitOfGeometricSequences) {
  EXPECT_NEAR(stability::aitken_limit(1.0, 0.5, 0.25), 0.0, 1e-15);
  EXPECT_NEAR(stability::aitken_limit(2.0, 1.5, 1.25), 1.0, 1e-15);
  EXPECT_TRUE(std::isnan(stability::aitken_limit(1.0, 0.5, 0.6)));   // not monotone
  EXPECT_TRUE(std::isnan(stability::aitken_limit(1.0, 0.5, -0.1)));  // not contracting
}

}  // namespace
}  // namespace stripes

namespace stripes {
namespace {

TEST(Judge, IllPosednessEvidenceAgainstTheSpectrumsDecision) {
  const stability::ClassifySettings cs;
  const stability::Band none;
  // A certified growing mode at +0.05 (model I, no band).
  const auto sp = stability::classify(finite({0.05, -1.0}), finite({0.05 + 1e-10, -1.0 + 1e-10}), none, cs);
  const auto dec = stability::decide(sp, stability::DispersionSettings{});
  ASSERT_EQ(dec.sign, +1);
  auto point = [&] {
    stability::Point p;
    p.sigma = sp.eig[dec.report].sigma, p.physical = p.converged = true;
    return p;
  };
  using stability::Criterion;
  {  // growth with the resolution, the frozen analysis ill-posed: ill-posed, no growth rate
    auto p = point();
    stability::judge(p, dec, sp, Criterion::ill_posed, true);
    EXPECT_EQ(p.verdict, Verdict::ill_posed);
    EXPECT_TRUE(std::isnan(stability::reported_sigma(p).real()));
  }
  {  // the same growth, criterion unknown: ill-posed too (it is not shown well-posed)
    auto p = point();
    stability::judge(p, dec, sp, Criterion::unknown, true);
    EXPECT_EQ(p.verdict, Verdict::ill_posed);
  }
  {  // growth, well-posed criterion, but a certified eigenvalue: its sign stands
    auto p = point();
    stability::judge(p, dec, sp, Criterion::well_posed, true);
    EXPECT_EQ(p.verdict, Verdict::unstable);
    EXPECT_EQ(p.sign, +1);
  }
  {  // growth, well-posed criterion, no certified sign: reason 2
    const auto sp2 = stability::classify(finite({0.3, -1.0}), finite({0.2, -1.0 + 1e-10}), none, cs);
    const auto dec2 = stability::decide(sp2, stability::DispersionSettings{});
    ASSERT_EQ(dec2.sign, 0);
    stability::Point p;
    stability::judge(p, dec2, sp2, Criterion::well_posed, true);
    EXPECT_EQ(p.verdict, Verdict::unresolved);
    EXPECT_EQ(p.reason, Reason::grows_with_resolution);
  }
  {  // frozen analysis ill-posed, no growth shown: reason 7, whatever the spectrum says
    auto p = point();
    stability::judge(p, dec, sp, Criterion::ill_posed, false);
    EXPECT_EQ(p.verdict, Verdict::unresolved);
    EXPECT_EQ(p.reason, Reason::frozen_only);
    EXPECT_FALSE(p.physical);
  }
  {  // a level that could not be built keeps reason 3 on an undecided point
    const auto sp3 = stability::classify(finite({1e-4, -1.0}), finite({1.5e-4, -1.0 + 1e-10}), none, cs);
    const auto dec3 = stability::decide(sp3, stability::DispersionSettings{});
    stability::Point p;
    p.reason = Reason::no_level;
    stability::judge(p, dec3, sp3, Criterion::well_posed, false);
    EXPECT_EQ(p.verdict, Verdict::unresolved);
    EXPECT_EQ(p.reason, Reason::no_level);
  }
}

}  // namespace
}  // namespace stripes

namespace stripes {
namespace {

stability::Eigen1 certain(cplx s, double err) {
  stability::Eigen1 e;
  e.sigma = s, e.cls = Class::physical, e.converged = true, e.error = err;
  e.partner = s, e.partner2 = s, e.drift = err, e.drift2 = err, e.spacing = 1e-2;
  return e;
}

// A family's verdict (-<command>_family) is about that family alone, certified as the whole spectrum's
// is: 29.9°, k ~ 0.12 has a growing real (stationary) mode beside a decaying oscillatory pair.
TEST(Decide, AFamilyIsJudgedOnItsOwnEigenvalues) {
  stability::Spectrum sp;
  sp.kx = 0.0, sp.ky = 0.12;
  sp.eig = {certain({4e-3, 0.0}, 1e-9), certain({-8.9e-5, 0.0343}, 1e-10), certain({-8.9e-5, -0.0343}, 1e-10),
            certain({-0.05, 0.0}, 1e-9)};
  stability::DispersionSettings s;
  const auto any = stability::decide(sp, s);
  EXPECT_EQ(any.verdict, Verdict::unstable);
  EXPECT_EQ(any.report, 0);
  s.family = stability::Family::stationary;
  EXPECT_EQ(stability::decide(sp, s).verdict, Verdict::unstable);
  s.family = stability::Family::oscillatory;
  const auto osc = stability::decide(sp, s);
  EXPECT_EQ(osc.verdict, Verdict::stable);
  EXPECT_EQ(osc.report, 1);  // the oscillatory family's rightmost
  // The oscillatory pair growing, uncertain: not stable for that family.
  sp.eig[1] = certain({2e-9, 0.0343}, 1e-9);
  EXPECT_EQ(stability::decide(sp, s).verdict, Verdict::unresolved);
  // The continuous spectrum is real: it belongs to the stationary family.
  sp.eig[1] = certain({-8.9e-5, 0.0343}, 1e-10);
  sp.band = band(-0.4, 1e-4);
  EXPECT_EQ(stability::decide(sp, s).verdict, Verdict::stable);
  s.family = stability::Family::stationary;
  EXPECT_EQ(stability::decide(sp, s).reason, Reason::unstable_continuum);
  // At k_x != 0 every eigenvalue is complex: the family is ignored.
  sp.band = {};
  sp.kx = 0.1;
  s.family = stability::Family::oscillatory;
  EXPECT_EQ(stability::decide(sp, s).verdict, Verdict::unstable);
  EXPECT_THROW(stability::parse_family("both"), std::invalid_argument);
  EXPECT_EQ(stability::parse_family(stability::family_name(stability::Family::oscillatory)), stability::Family::oscillatory);
}

}  // namespace
}  // namespace stripes
