#pragma once
// Longitudinal stripes in a coarse-grained y-z chute (`stripes dem stripes <run.h5>`,
// docs/stripes_dem.md): per time block the cross-slope profiles of surface height h(y), surface
// velocity u_s(y) and depth-averaged packing fraction phi(y); the amplitude of each lateral Fourier
// mode n (wavelength ly/n) over time, its growth rate (least-squares slope of ln amplitude against
// time), the dominant mode, and whether the fast regions are high and dense (the PRL's dense
// regime) or low (the dilute one). Pure analysis of the block sums of an Accumulator.
#include <string>
#include <vector>

#include "stripes/cg/fields.hpp"

namespace stripes::cg {

struct StripeSpec {
  double z_base = 0;             // base top [d]: heights are measured from it
  double surface_fraction = 0.5; // surface: highest z where phi reaches this fraction of the column's maximum
  double surface_depth = 2.0;    // u_s: mass-weighted u_x over this depth below the surface [d]
  int n_max = 6;                 // modes 1..n_max are candidates; n_max+1..3 n_max measure the noise
  double t_from = 0;             // growth-rate fit window [sqrt(d/g)] (block mid-times)
  double t_to = 1e300;
  int last_blocks = 3;           // dominant mode and signs from the mean of the window's last blocks
  double noise_factor = 3.0;     // stripes seen: dominant u_s amplitude > this times the noise rms
  double min_modulation = 0.02;  // ... and at least this fraction of the mean u_s (the PRL's stripes: ~0.2)
};

// Cross-slope profiles, one row of ny values per time block (row-major blocks x ny).
struct StripeProfiles {
  int blocks = 0, ny = 0;
  double ly = 0;
  std::vector<double> t;         // block mid-times [sqrt(d/g)]
  std::vector<double> y;         // node positions [d]
  std::vector<double> h;         // surface height above z_base [d]
  std::vector<double> u_s;       // surface downslope velocity [sqrt(g d)]
  std::vector<double> phi;       // depth-averaged packing fraction: mass / h
  std::vector<double> mass;      // mass per area, integral of phi dz [rho_s d]
};
// From the blocks of a yz accumulator; t_first is the time of its first sample. Throws
// std::invalid_argument on a z grid.
StripeProfiles stripe_profiles(const Accumulator& a, double t_first, const StripeSpec& s);

// Amplitude of mode n of a periodic profile f_j (j < ny, uniform): |2/ny sum f_j e^{-2 pi i n j/ny}|,
// the amplitude A of A cos(2 pi n y/ly + phase).
double mode_amplitude(const double* f, int ny, int n);

struct RateFit {
  double rate = 0, err = 0;      // slope of ln A against t and its standard error [sqrt(g/d)]
  int points = 0;
};
// Least squares of ln a against t over the points with t in [t_from, t_to] and a > 0; err is the
// slope's standard error from the residual scatter (0 with fewer than three points).
RateFit fit_growth(const std::vector<double>& t, const std::vector<double>& a, double t_from, double t_to);

struct FieldModes {
  std::vector<double> amplitude; // blocks x n_max: mode n at column n - 1
  std::vector<double> noise;     // per block: rms amplitude of the modes n_max+1..3 n_max
  std::vector<double> mean;      // per block: the profile's mean
  // per mode n = 1..n_max, of the relative amplitude amplitude / mean: in an accelerating flow the
  // velocity's fluctuations grow with the velocity, which is no instability
  std::vector<RateFit> growth;
  std::vector<RateFit> growth_abs;  // of the amplitude itself
};

struct StripeResult {
  FieldModes h, u_s, phi;
  std::vector<int> window;       // blocks inside the fit window
  int dominant_n = 0;            // largest mean u_s amplitude over the window's last blocks
  double lambda = 0, h_mean = 0, lambda_over_h = 0;
  double u_mean = 0, phi_mean = 0;
  double amplitude = 0, noise = 0;  // of u_s's dominant mode over the last blocks
  RateFit growth, growth_abs;    // of u_s's dominant mode (relative, absolute amplitude)
  bool above_noise = false;      // amplitude > noise_factor * noise
  bool seen = false;             // above the noise and modulation >= min_modulation
  double modulation = 0;         // amplitude / mean u_s
  double corr_u_h = 0, corr_u_phi = 0;  // correlation over y of the modes 1..n_max of u_s with h, phi
  // dense (fast = high and dense), dilute (fast = low), high (fast = high, density uncorrelated),
  // mixed, none (no stripes); a correlation counts when |corr| > 0.3
  std::string regime;
};
StripeResult analyse_stripes(const StripeProfiles& p, const StripeSpec& s);

// The least-squares trend of y(t) over [t_from, t_to]: slope × (window span), its standard error,
// and the mean of y there. Throws std::invalid_argument with fewer than three samples in the window.
struct Trend {
  double change = 0, error = 0, mean = 0;
};
Trend trend(const std::vector<double>& t, const std::vector<double>& y, double t_from, double t_to);

// Whether a mean velocity series is steady over [t_from, t_to]: its trend relative to the mean,
// against +-tolerance: accelerating / decelerating / steady.
std::string flow_state(const std::vector<double>& t, const std::vector<double>& u, double t_from, double t_to,
                       double tolerance, double* relative_change);

// The flow-state rule of docs/dem.md ("Flow states"), fixed before the steady-range runs of issue 19.
struct FlowRule {
  double window = 100.0;          // the run's last window [sqrt(d/g)]
  double tolerance = 0.02;        // steady: |relative change of the mean velocity over the window| <= this
  double arrest_velocity = 0.01;  // arrested: mean velocity below this [sqrt(g d)]
  double trend_sigmas = 2.0;      // a bulk field trends when |its change| exceeds this × its standard error
};
// One block-mean series of a bulk field (I, mu, phi of the bulk cells), by block mid-time.
struct BulkSeries {
  std::string name;
  std::vector<double> t, value;
};
struct FlowVerdict {
  std::string state;           // arrested, steady, accelerating, decelerating, unsteady
  double relative_change = 0;  // of the mean velocity over the window
  double mean_velocity = 0;    // over the window [sqrt(g d)]
  std::vector<Trend> bulk;     // each bulk series' trend over the window (in the order given)
  std::string trending;        // the bulk fields that trend (comma-separated), when unsteady
};
// t, u: the run's mean-velocity series; t_end: the end of the run (the window is [t_end − window, t_end],
// which the series must cover: std::invalid_argument otherwise, as for a bulk series with fewer than
// three blocks in it).
FlowVerdict classify_flow(const std::vector<double>& t, const std::vector<double>& u, const std::vector<BulkSeries>& bulk,
                          double t_end, const FlowRule& rule = {});

}  // namespace stripes::cg
