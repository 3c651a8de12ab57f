#pragma once
// The bundled reference DEM (issue 4): monodisperse soft spheres on a rough inclined base.
//
// Units: particle diameter d, gravity g and solid density rho_s are 1 (mass pi/6, moment of
// inertia m d^2/10); time in sqrt(d/g); k_n, k_t are forces per length, in rho_s g d^2.
//
// Contact law (Cundall & Strack 1979; Silbert et al. 2001), for a pair i,j with normal
// n = (x_i - x_j)/r, overlap delta = d - r and effective mass m_eff:
//   F_n = (k_n delta - m_eff gamma_n v_n) n            (v_n = (v_i - v_j).n; not clipped at 0)
//   F_t = -k_t s - m_eff gamma_t v_t,  |F_t| <= mu_p |F_n|   (s: tangential spring, history)
// Frozen base grains are infinitely massive: m_eff = m for a grain-base contact, m/2 for two grains
// (the convention of LAMMPS's fix freeze; docs/dem.md gives the resulting base restitution).
// gamma_n follows from the restitution e of a grain-grain collision; dt = dt_fraction * t_c.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace stripes::dem {

struct V3 {
  double x = 0, y = 0, z = 0;
};

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kMass = kPi / 6.0;          // rho_s d^3 pi/6
inline constexpr double kInertia = kMass / 10.0;    // (2/5) m (d/2)^2
inline constexpr double kRadius = 0.5;

struct ContactParams {
  double kn = 5.0e4;            // normal stiffness [rho_s g d^2]
  double e = 0.8;               // grain-grain restitution
  double kt_ratio = 2.0 / 7.0;  // k_t / k_n
  double mu = 0.5;              // Coulomb friction coefficient mu_p
  double gamma_t = 0.0;         // tangential damping rate [sqrt(g/d)] (explicit; LAMMPS NULL = gamma_n/2)
  double dt_fraction = 0.1;     // dt / t_c
};

// Quantities derived from ContactParams (never set by hand).
struct Derived {
  double kn, kt, mu, gamma_n, gamma_t;
  double tc;   // grain-grain binary collision time
  double dt;   // dt_fraction * tc
  double tc_base, e_base;  // collision time and restitution of a grain hitting a frozen base grain
};
Derived derive(const ContactParams& p);

struct Box {
  double lx = 10, ly = 10;  // periodic in x (downslope) and y (cross-slope); open in z
};

struct NeighbourParams {
  double skin = 0.15;  // Verlet skin [d]
  // Rebuild test. Always valid: no grain has moved skin/2 since the build (the classic test, as
  // LAMMPS's `neigh_modify check yes`). With `streaming`, the list is also kept while a second
  // sufficient condition holds, measured in the frame of the mean flow at each height (derived in
  // docs/dem.md): in a sheared chute the mean downslope motion does not bring grains together.
  bool streaming = true;
};

// A pair of the neighbour list (array indices; the spring is in System::shear()).
struct Pair {
  std::int32_t i, j;
};

class System {
 public:
  System(const ContactParams& cp, const Box& box, const NeighbourParams& np = {});

  // Gravity of magnitude 1 tilted by theta (degrees): g = (sin theta, 0, -cos theta).
  void set_theta(double theta_deg);
  void set_gravity(V3 g) { grav_ = g; }
  V3 gravity() const { return grav_; }
  // An optional flat plane at z = wall_z (used only to pour the base): spring-dashpot normal force
  // (m_eff = m) and a viscous tangential force m gamma_n v_contact capped at mu_p |F_n| (no history).
  void set_wall(bool on, double wall_z = 0.0) { wall_ = on, wall_z_ = wall_z; }

  // Particles. Tags are assigned in the order of addition (0, 1, ...).
  void add(V3 x, V3 v, bool frozen, V3 w = {});
  std::size_t size() const { return x_.size(); }

  // Builds the neighbour list and the forces at the current state (call after adding particles).
  void setup();
  // One velocity-Verlet step.
  void step() { run(1); }
  void run(long nsteps);  // the state is synchronous (x, v, w at the same time) when it returns

  // State. The arrays are sorted by neighbour cell at every list build (tag() maps to the order of
  // addition): index order is spatial order, so a grain's partners lie nearby in memory.
  const std::vector<V3>& x() const { return x_; }
  const std::vector<V3>& v() const { return v_; }
  const std::vector<V3>& w() const { return w_; }
  const std::vector<V3>& f() const { return f_; }
  const std::vector<V3>& torque() const { return t_; }
  const std::vector<std::int64_t>& tag() const { return tag_; }
  const std::vector<std::uint8_t>& frozen() const { return frozen_; }
  std::vector<V3>& v_mut() { return v_; }
  std::vector<V3>& w_mut() { return w_; }

  // Neighbour list (half list; pairs of two frozen grains are excluded) and per-pair results of the
  // last force evaluation: tangential spring and, when kept (set_keep_pair_forces, for
  // coarse-graining observers: costs a store per pair), the force on i (on j it is minus this;
  // zero for pairs not in contact).
  const std::vector<Pair>& pairs() const { return pairs_; }
  void set_keep_pair_forces(bool on) { keep_pair_forces_ = on; }
  const std::vector<V3>& pair_force() const { return pf_; }
  const std::vector<V3>& shear() const { return shear_; }
  // Minimum-image separation x_i - x_j.
  V3 separation(std::size_t i, std::size_t j) const;

  long step_count() const { return step_; }
  double time() const { return static_cast<double>(step_) * d_.dt; }
  const Derived& derived() const { return d_; }
  const ContactParams& contact() const { return cp_; }
  const Box& box() const { return box_; }
  const NeighbourParams& neighbour() const { return np_; }
  double max_overlap() const { return max_overlap_; }    // over the last force evaluation [d]
  double peak_overlap() const { return peak_overlap_; }  // over the steps of the last run() [d]
  long rebuilds() const { return rebuilds_; }

  // Diagnostics.
  double kinetic_energy() const;    // translational + rotational, mobile grains
  double elastic_energy() const;    // 1/2 k_n delta^2 + 1/2 k_t |s|^2 over contacts
  double potential_energy() const;  // -m g_z z of the flowing grains (meaningful for g_x = g_y = 0)
  V3 momentum() const;              // mobile grains
  V3 base_force() const;            // total contact force on frozen grains (sum of pair forces)

  // First problem found ("" if none): NaN, overlap above `max_overlap`, a grain below zmin.
  std::string check_health(double max_overlap, double zmin) const;

  // Checkpoint support: the complete dynamic state, bit for bit.
  struct State {
    long step = 0, rebuilds = 0, build_step = 0;
    std::vector<V3> stream;  // mean-flow velocity per cell layer at the last build
    std::vector<V3> x, v, w, f, t, xref;
    std::vector<std::int64_t> tag;
    std::vector<std::uint8_t> frozen;
    std::vector<Pair> pairs;
    std::vector<V3> shear;
    double max_overlap = 0;  // of the last force evaluation (reported before the first new step)
  };
  State state() const;
  void restore(const State& s);  // rebuilds the same list from xref; history copied

 private:
  // Linked cells of side >= d + skin over the box and the height of the grains (z-major).
  struct Cells {
    int nx = 0, ny = 0, nz = 0;
    double cx = 0, cy = 0, cz = 0, z0 = 0;
  };
  void rebuild();
  bool list_valid(double max_d2, double max_s2, double t_since_build) const;
  void bin(const std::vector<V3>& pos);  // cells_, cstart_ and perm_ (new -> old) for `pos`
  void build_list();                     // from xref_, which must be in cell order
  void hand_over_springs();              // old list (old indices) -> new list, through perm_
  void set_split(int threads);           // split_ from share_ of the estimated work
  void balance(int threads);             // share_ (and split_) from the threads' measured busy times
  void set_stream();                     // stream_ from the velocities at a build
  int threads() const;
  std::pair<std::size_t, std::size_t> own_range(int t, int nt) const;
  // kick: also the closing half kick; drift_after: then the next step's opening kick and drift
  // (all fused, one parallel region)
  void forces(bool kick, bool drift_after = false);
  struct Displacement {
    double d2 = 0, s2 = 0;  // largest squared displacement since the build: plain, mean-flow frame
  };
  Displacement kick_drift(std::size_t i0, std::size_t i1, double ts, bool closing, bool opening, int pass);
  void drift();  // all grains, into disp_

  ContactParams cp_;
  Derived d_;
  Box box_;
  NeighbourParams np_;
  V3 grav_{0, 0, -1};
  bool wall_ = false;
  double wall_z_ = 0;

  std::vector<V3> x_, v_, w_, f_, t_, xref_;
  std::vector<std::int64_t> tag_;
  std::vector<std::uint8_t> frozen_;

  // half list, CSR by first grain
  std::vector<std::int32_t> start_;  // size n+1
  std::vector<Pair> pairs_;
  std::vector<V3> shear_, pf_;        // per pair: tangential spring, force on i (if kept)
  std::vector<std::uint8_t> touch_;   // per pair: 1 if the spring may be non-zero (was in contact)
  bool keep_pair_forces_ = false;
  struct Remote {
    std::int32_t j;
    V3 f, t;
  };
  std::vector<std::vector<Remote>> remote_;  // per thread: contributions to late grains, list order
  std::vector<double> work_;         // per grain: estimated force work, from the last build
  std::vector<double> work_sum_;     // prefix sums of work_ (size n + 1)
  std::vector<double> share_;        // per thread: its share of the work (balance; not in the bits)
  std::vector<double> busy_;         // per thread: seconds of work in the last force evaluation
  std::vector<std::size_t> split_;   // per thread: first grain of its range (drift and forces)
  std::vector<std::uint8_t> late_;   // per grain: 1 if another thread's pairs react on it
  // per grain: lowest and highest first grain of the pairs that list it second (none: max, -1)
  std::vector<std::int32_t> react_lo_, react_hi_;
  Cells cells_;
  // The mean-flow frame of the rebuild test: velocity (x, y) per cell layer at the last build, its
  // largest jump between adjacent layers, the step of the last build.
  std::vector<V3> stream_;
  double stream_jump_ = 0;
  long build_step_ = 0;
  std::vector<std::int32_t> cstart_, cell_, perm_;  // cell ranges, cell of each grain, sort order
  // work arrays kept between builds (no allocation and page faults on the way)
  std::vector<std::vector<Pair>> ws_buf_;  // per thread: the pairs of its grains
  std::vector<std::int32_t> ws_fill_;
  struct Scratch {  // the per-grain arrays in the new order, swapped in
    std::vector<V3> x, v, w, f, t;
    std::vector<std::int64_t> tag;
    std::vector<std::uint8_t> fr;
  } ws_;
  std::vector<std::int32_t> old_start_;             // the previous list, for the spring hand-over
  std::vector<Pair> old_pairs_;
  std::vector<V3> old_shear_;

  long step_ = 0, rebuilds_ = 0;
  double max_overlap_ = 0, peak_overlap_ = 0;
  Displacement disp_;
  bool ready_ = false;
};

}  // namespace stripes::dem
