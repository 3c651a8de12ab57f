#pragma once
// The `dem_` options of a case file (docs/dem.md lists them with units and defaults), read once for
// `dem base`, `dem run` and `bench dem`.
#include <cstdint>
#include <string>
#include <vector>

#include "stripes/dem/system.hpp"

namespace stripes::io {
class Options;
}

namespace stripes::dem {

struct DemCase {
  ContactParams contact;
  NeighbourParams neighbour;
  Box box{24.3, 120.15};
  double theta = 37.0;         // [deg]
  std::uint64_t seed = 1;
  // base (`dem base`)
  double base_layer = 4.0;     // solid height of the poured layer [d]
  double base_settle = 20.0;   // settling time [sqrt(d/g)]
  double base_keep = 1.5;      // grains with centre below this height above the plane are the base [d]
  std::string base_file;       // "" : out/<case>_dem_base.h5
  // flow (`dem run`)
  long n = 55761;              // flowing grains
  double t_end = 100.0;        // [sqrt(d/g)]
  double series_dt = 0.5;      // time-series interval
  double checkpoint_dt = 10.0; // checkpoint interval (simulated time)
  double snapshot_dt = 0.0;    // snapshot interval (0: only on SIGUSR1)
  double progress = 10.0;      // wall seconds between progress lines
  double overlap_warn = 0.01, overlap_fail = 0.1;  // [d]
  int threads = 0;             // OpenMP threads (0: OMP_NUM_THREADS / all cores)
  bool fresh = false;          // ignore an existing checkpoint
  // benchmark (`bench dem`)
  double bench_develop = 20.0; // flow development before timing, if no developed state is given
  long bench_steps = 2000;     // timed steps per code and core count
  int bench_repeat = 5;        // interleaved rounds; the best of each is reported
  std::string bench_start;     // a `dem run` output/checkpoint to start from ("" : develop)
  std::string lammps = "lmp";  // LAMMPS executable ("" : skip LAMMPS)
  std::string bench_dir;       // where the LAMMPS deck and data go ("" : out/<case>_bench_dem)
};

// Reads every dem_ key (prefix "dem_"). Throws io::InputError on bad values.
DemCase read_dem_case(io::Options& o);

// Memory a system of `grains` grains takes at its peak (checkpoint writing): the System's arrays,
// about 300 B per grain and 100 B per neighbour pair (3.6 pairs per grain in a dense flow), and
// the checkpoint's copy of the state, about 300 B more. An estimate, meant to be generous.
inline constexpr std::uint64_t kBytesPerGrain = 1024;

// Refuses (io::InputError, naming `option` and the bytes needed) a size whose arrays would not fit
// in the memory the machine has available now, or whose indices would not fit 32 bits.
void check_fits_memory(long long grains, const std::string& option);

// Steps in a simulated time interval, at least 1 (0 stays 0).
long steps_for(double t, double dt);

// `dem base`: pours base_layer of grains onto a flat frictionless plane at z = 0 (vertical gravity),
// lets them settle for base_settle, keeps those with centre below base_keep. Deterministic from the
// seed (and the thread count). Returns the base grain centres.
std::vector<V3> pour_base(const DemCase& c, double* ke_per_grain_end);

// Points of a 0.1 d grid of the base plane through which a grain falling straight down would meet
// no base grain (horizontal distance >= 1 from all of them): holes a grain can fall through.
long count_holes(const std::vector<V3>& base, const Box& box);

// `dem run` start: the frozen base, then n grains on a jittered lattice above it (seeded).
// Returns the top of the base z_base = mean base-grain height + 1/2.
double place_flow(System& s, const std::vector<V3>& base, long n, std::uint64_t seed);

}  // namespace stripes::dem
