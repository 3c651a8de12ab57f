#pragma once
// The fields policy: what one sample adds at each node (raw sums, linear in the grains and
// contacts of the sample), time blocks of those sums for error bars, and the continuum fields
// derived from them (packing fraction, velocity, stresses, spin, granular temperature).
// Sign convention: stress positive in tension (docs/conventions.md), so a static pile has
// sigma_zz < 0; docs/cg.md gives every formula.
#include <cstdint>
#include <string>
#include <vector>

#include "stripes/cg/grid.hpp"
#include "stripes/cg/sums.hpp"

namespace stripes::io {
class H5File;
}

namespace stripes::cg {

// One instant: the grains (mobile ones only carry mass fields) and the contacts.
struct Grain {
  V3 x, v, w;
  double m = dem::kMass;
  bool mobile = true;
};
struct Contact {
  V3 xi;  // centre of grain i
  V3 r;   // branch vector x_i - x_j (minimum image)
  V3 f;   // force on i from j (on j it is -f)
};
struct Frame {
  std::vector<Grain> grains;
  std::vector<Contact> contacts;
};

// The raw sums per node: the typed fields of sums.hpp (raw::count numbers per cell).
class Accumulator {
 public:
  // block: samples per time block (error bars, bootstrap); the last, partial block is kept too.
  Accumulator(const Grid& g, const Kernel& kz, const Kernel& ky, long block);
  void add(const Frame& f);
  // sums over all samples, and of squared samples (MercuryDPM's variance of single samples)
  const std::vector<double>& sum() const { return sum_; }
  const std::vector<double>& sum_sq() const { return sq_; }
  long samples() const { return samples_; }
  // sums per block (block b: block_sums()[b], block_samples()[b] samples)
  const std::vector<std::vector<double>>& block_sums() const { return blocks_; }
  const std::vector<long>& block_samples() const { return block_n_; }
  long block() const { return block_; }
  const Grid& grid() const { return coords_.grid(); }
  const Kernel& kernel_z() const { return kz_; }
  const Kernel& kernel_y() const { return ky_; }
  double sample_dt = 0;  // simulated time between samples (recorded) [sqrt(d/g)]
  V3 gravity{0, 0, -1};  // recorded for the momentum balance

  void save(io::H5File& f, const std::string& group) const;
  void load(const io::H5File& f, const std::string& group);  // same grid and kernel, else throws

 private:
  Coordinates coords_;
  Kernel kz_, ky_;
  long block_;
  long samples_ = 0;
  std::vector<double> sum_, sq_, frame_, full_;
  std::vector<std::vector<double>> blocks_;
  std::vector<long> block_n_;
};

// Continuum fields per cell from raw sums over n samples (time means of the raw sums first, then
// the ratios: the velocity is <p>/<rho>, the kinetic stress -(<M> - <p><p>/<rho>)).
struct Fields {
  int cells = 0;
  std::vector<double> phi;                       // rho / rho_s
  std::vector<double> u;                         // 3 per cell [sqrt(g d)]
  std::vector<double> stress_contact;            // 9 per cell, row-major [rho_s g d]
  std::vector<double> stress_kinetic;            // 9 per cell (symmetric)
  std::vector<double> stress;                    // contact + kinetic
  std::vector<double> spin;                      // <sum m w psi>/<rho>, 3 per cell [sqrt(g/d)]
  std::vector<double> temperature;               // -tr(stress_kinetic) / (3 rho) [g d]
  std::vector<double> mass_above;                // integral of rho from z up [rho_s d]
};
Fields derive(const std::vector<double>& sum, long samples, int cells);

// Mean fields and their standard errors from the blocks (the spread of the block means over
// sqrt(blocks - 1); zero with fewer than two blocks). Partial blocks weigh by their samples.
struct Estimate {
  Fields mean, error;
  int blocks = 0;
};
Estimate estimate(const Accumulator& a);

// Coarse-grained output group: grid, kernel, raw sums and blocks, mean fields and errors.
void write_fields(io::H5File& f, const std::string& group, const Accumulator& a);
// The accumulator stored in such a group (grid and kernel from its attributes).
Accumulator read_accumulator(const io::H5File& f, const std::string& group);
// Time of a's first sample in the run file f [sqrt(d/g)]: `dem run` samples on multiples of the
// sampling interval, from the first step at or after -cg_t_start (its provenance; 0 when absent).
double first_sample_time(const io::H5File& f, const Accumulator& a);
// The inclination of the chute an accumulator was recorded in, from its gravity vector [deg].
double inclination_deg(const Accumulator& a);
// Mid-time of each of a's blocks (the last may be partial) given its first sample's time.
std::vector<double> block_mid_times(const Accumulator& a, double t_first);

// Steady uniform chute check on a z grid (or the y-average of a yz grid): the largest of
// |sigma_az(z) - g_a int_z^top rho dz'| (a = x, z) over nodes at or above z_from, divided by the
// weight per area above the lowest of them. The balance with the mobile grains' weight holds where
// no immobile grain lies within the kernel's reach: z_from = highest base grain + reach.
double momentum_residual(const Accumulator& a, double z_from);
// The profile behind it: per node at or above z_from (y-averaged), the residuals
// r_a = sigma_az - g_a W (a = x, z), the weight |g| W and the stresses sigma_xz, sigma_zz.
struct Balance {
  std::vector<double> z, rx, rz, weight, sxz, szz;
};
Balance balance(const Fields& f, const Grid& g, V3 gravity, double z_from);

}  // namespace stripes::cg
