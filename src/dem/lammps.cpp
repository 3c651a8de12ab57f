#include "stripes/dem/lammps.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace stripes::dem {

void write_lammps_data(const System& s, const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write LAMMPS data file '" + path + "'");
  double zlo = 0, zhi = 1;
  for (std::size_t i = 0; i < s.size(); ++i) {
    zlo = i == 0 ? s.x()[i].z : std::min(zlo, s.x()[i].z);
    zhi = i == 0 ? s.x()[i].z : std::max(zhi, s.x()[i].z);
  }
  std::fprintf(f, "stripes dem state at step %ld (t = %.17g), spatially sorted\n\n", s.step_count(), s.time());
  std::fprintf(f, "%zu atoms\n2 atom types\n\n", s.size());
  std::fprintf(f, "0 %.17g xlo xhi\n0 %.17g ylo yhi\n%.17g %.17g zlo zhi\n\n", s.box().lx, s.box().ly, zlo - 1.0,
               zhi + 2.0);
  std::fprintf(f, "Atoms # sphere\n\n");
  const double density = 1.0;  // mass = density * pi/6 d^3 = pi/6
  for (std::size_t i = 0; i < s.size(); ++i) {
    V3 x = s.x()[i];
    x.x = std::fmod(x.x, s.box().lx);
    if (x.x < 0) x.x += s.box().lx;
    x.y = std::fmod(x.y, s.box().ly);
    if (x.y < 0) x.y += s.box().ly;
    std::fprintf(f, "%zu %d 1 %.17g %.17g %.17g %.17g\n", i + 1, s.frozen()[i] ? 2 : 1, density, x.x, x.y, x.z);
  }
  std::fprintf(f, "\nVelocities\n\n");
  for (std::size_t i = 0; i < s.size(); ++i) {
    const V3 v = s.v()[i], w = s.w()[i];
    std::fprintf(f, "%zu %.17g %.17g %.17g %.17g %.17g %.17g\n", i + 1, v.x, v.y, v.z, w.x, w.y, w.z);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write LAMMPS data file '" + path + "'");
}

std::string lammps_deck(const System& s, const LammpsDeck& d) {
  const Derived& p = s.derived();
  const double th = d.theta_deg * kPi / 180.0;
  std::ostringstream o;
  o.precision(17);
  o << "# written by `stripes bench dem`: the same chute as stripes' DEM (docs/dem.md)\n"
    << "units lj\natom_style sphere\ndimension 3\nboundary p p m\nnewton on\n"
    << "comm_modify vel yes\n"
    << "read_data " << d.data_file << "\n"
    << "group flow type 1\ngroup base type 2\n"
    // Kn Kt gamma_n gamma_t xmu dampflag: gamma_t explicit (NULL would mean gamma_n / 2)
    << "pair_style gran/hooke/history " << p.kn << " " << p.kt << " " << p.gamma_n << " " << p.gamma_t << " "
    << p.mu << " 1\n"
    << "pair_coeff * *\n"
    << "neighbor " << s.neighbour().skin << " bin\n"
    << "neigh_modify delay 0 every 1 check yes exclude type 2 2\n"
    << "atom_modify sort " << d.sort_every << " 0.0\n"
    << "timestep " << p.dt << "\n"
    // base grains: zero force and torque, and infinitely massive in the contact law (m_eff = m)
    << "fix frz base freeze\n"
    << "fix int flow nve/sphere\n"
    << "fix grav flow gravity 1.0 vector " << std::sin(th) << " 0 " << -std::cos(th) << "\n"
    << "compute ke flow ke\n"
    << "thermo_style custom step atoms c_ke\nthermo " << d.thermo << "\nthermo_modify norm no lost error format float %.15g\n"
    << "run " << d.steps << "\n";
  return o.str();
}

}  // namespace stripes::dem
