// HDF5 layout of the coarse-graining (docs/cg.md, docs/output.md): the same group serves as a
// checkpoint (raw sums, bit for bit) and as the result (plus the derived fields and errors).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "stripes/cg/fields.hpp"
#include "stripes/io/h5.hpp"

namespace stripes::cg {

namespace {

void write_grid(io::H5File& f, const std::string& g, const Accumulator& a) {
  const Grid& gr = a.grid();
  f.attr(g, "coordinates", gr.coords == Grid::Coords::z ? std::string("z") : std::string("yz"));
  f.attr(g, "kernel", a.kernel_z().name());
  f.attr(g, "width_z", a.kernel_z().width());
  f.attr(g, "width_y", a.kernel_y().width());
  f.attr(g, "lx", gr.lx);
  f.attr(g, "ly", gr.ly);
  f.attr(g, "z0", gr.z0);
  f.attr(g, "dz", gr.dz);
  f.attr(g, "nz", static_cast<long long>(gr.nz));
  f.attr(g, "y0", gr.y0);
  f.attr(g, "dy", gr.dy);
  f.attr(g, "ny", static_cast<long long>(gr.ny));
  f.attr(g, "block", static_cast<long long>(a.block()));
  f.attr(g, "sample_dt", a.sample_dt);
  f.attr(g, "gx", a.gravity.x);
  f.attr(g, "gy", a.gravity.y);
  f.attr(g, "gz", a.gravity.z);
}

std::vector<double> flat_blocks(const std::vector<std::vector<double>>& b) {
  std::vector<double> o;
  for (const auto& v : b) o.insert(o.end(), v.begin(), v.end());
  return o;
}

}  // namespace

void Accumulator::save(io::H5File& f, const std::string& g) const {
  write_grid(f, g, *this);
  const std::size_t n = sum_.size();
  f.write(g + "/sum", sum_, "(see docs/cg.md)", "raw sums over all samples, cells x 23", grid().cells(), raw::count);
  f.write(g + "/sum_sq", sq_, "(see docs/cg.md)", "sums of the squared raw samples", grid().cells(), raw::count);
  f.write(g + "/samples", std::vector<long long>{samples_}, "1", "samples accumulated");
  f.write(g + "/block_sums", flat_blocks(blocks_), "(see docs/cg.md)", "raw sums per time block, blocks x (cells x 23)",
          blocks_.size(), n);
  f.write(g + "/block_samples", std::vector<long long>(block_n_.begin(), block_n_.end()), "1", "samples per block");
}

void Accumulator::load(const io::H5File& f, const std::string& g) {
  auto same = [&](const char* name, double v) {
    if (f.read_attr_double(g, name) != v)
      throw std::runtime_error(std::string("cg: the checkpoint's coarse-graining has another ") + name +
                               "; remove the checkpoint (or pass -dem_fresh) to start over");
  };
  const Grid& gr = grid();
  same("lx", gr.lx), same("ly", gr.ly), same("z0", gr.z0), same("dz", gr.dz), same("nz", gr.nz), same("y0", gr.y0);
  same("dy", gr.dy), same("ny", gr.ny), same("width_z", kz_.width()), same("width_y", ky_.width());
  same("block", static_cast<double>(block_));
  if (f.read_attr_string(g, "kernel") != kz_.name() ||
      f.read_attr_string(g, "coordinates") != (gr.coords == Grid::Coords::z ? "z" : "yz"))
    throw std::runtime_error("cg: the checkpoint's coarse-graining has another kernel or coordinates");
  const std::size_t n = sum_.size();
  sum_ = f.read_doubles(g + "/sum");
  sq_ = f.read_doubles(g + "/sum_sq");
  samples_ = f.read_integers(g + "/samples").at(0);
  const auto flat = f.read_doubles(g + "/block_sums");
  const auto bn = f.read_integers(g + "/block_samples");
  if (sum_.size() != n || sq_.size() != n || flat.size() != bn.size() * n)
    throw std::runtime_error("cg: checkpoint sums of the wrong shape");
  blocks_.clear(), block_n_.clear();
  for (std::size_t b = 0; b < bn.size(); ++b) {
    blocks_.emplace_back(flat.begin() + b * n, flat.begin() + (b + 1) * n);
    block_n_.push_back(bn[b]);
  }
}

double inclination_deg(const Accumulator& a) { return std::atan2(a.gravity.x, -a.gravity.z) * 180.0 / std::numbers::pi; }

double first_sample_time(const io::H5File& f, const Accumulator& a) {
  const double t_start = io::provenance_number(f, "-cg_t_start");
  return std::max(1.0, std::ceil((std::isnan(t_start) ? 0.0 : t_start) / a.sample_dt - 1e-9)) * a.sample_dt;
}

std::vector<double> block_mid_times(const Accumulator& a, double t_first) {
  std::vector<double> t;
  for (std::size_t b = 0; b < a.block_samples().size(); ++b)
    t.push_back(t_first + (static_cast<double>(b) * a.block() + 0.5 * (a.block_samples()[b] - 1.0)) * a.sample_dt);
  return t;
}

Accumulator read_accumulator(const io::H5File& f, const std::string& g) {
  if (!f.exists(g + "/sum")) throw std::runtime_error("'" + f.path() + "' has no coarse-grained group " + g);
  const Kernel::Type t = Kernel::parse(f.read_attr_string(g, "kernel"));
  const Kernel kz(t, f.read_attr_double(g, "width_z")), ky(t, f.read_attr_double(g, "width_y"));
  Grid gr;
  gr.coords = f.read_attr_string(g, "coordinates") == "z" ? Grid::Coords::z : Grid::Coords::yz;
  gr.lx = f.read_attr_double(g, "lx"), gr.ly = f.read_attr_double(g, "ly");
  gr.z0 = f.read_attr_double(g, "z0"), gr.dz = f.read_attr_double(g, "dz");
  gr.nz = static_cast<int>(f.read_attr_double(g, "nz"));
  gr.y0 = f.read_attr_double(g, "y0"), gr.dy = f.read_attr_double(g, "dy");
  gr.ny = static_cast<int>(f.read_attr_double(g, "ny"));
  Accumulator a(gr, kz, ky, static_cast<long>(f.read_attr_double(g, "block")));
  a.sample_dt = f.read_attr_double(g, "sample_dt");
  a.gravity = {f.read_attr_double(g, "gx"), f.read_attr_double(g, "gy"), f.read_attr_double(g, "gz")};
  a.load(f, g);
  return a;
}

void write_fields(io::H5File& f, const std::string& g, const Accumulator& a) {
  f.group(g);
  a.save(f, g);
  const Grid& gr = a.grid();
  std::vector<double> z(gr.nz), y(gr.ny);
  for (int k = 0; k < gr.nz; ++k) z[k] = gr.z(k);
  for (int j = 0; j < gr.ny; ++j) y[j] = gr.y(j);
  f.write(g + "/z", z, "d", "node heights (cells are z-major: cell = k ny + j)");
  f.write(g + "/y", y, "d", "node cross-slope positions");
  const Estimate e = estimate(a);
  f.attr(g, "blocks", static_cast<long long>(e.blocks));
  const std::size_t c = static_cast<std::size_t>(gr.cells());
  for (int which = 0; which < 2; ++which) {
    const Fields& x = which ? e.error : e.mean;
    const std::string h = g + (which ? "/error" : "/mean");
    const std::string pre = which ? "standard error (blocks) of the " : "";
    f.group(h);
    f.write(h + "/phi", x.phi, "1", pre + "packing fraction rho/rho_s", c, 1);
    f.write(h + "/u", x.u, "sqrt(g d)", pre + "mass-weighted velocity", c, 3);
    f.write(h + "/stress", x.stress, "rho_s g d", pre + "total stress (tension positive), row-major", c, 9);
    f.write(h + "/stress_contact", x.stress_contact, "rho_s g d", pre + "contact stress -sum f r int psi", c, 9);
    f.write(h + "/stress_kinetic", x.stress_kinetic, "rho_s g d", pre + "kinetic stress -rho <v'v'>", c, 9);
    f.write(h + "/spin", x.spin, "sqrt(g/d)", pre + "mass-weighted grain angular velocity", c, 3);
    f.write(h + "/temperature", x.temperature, "g d", pre + "granular temperature <v'.v'>/3", c, 1);
    f.write(h + "/mass_above", x.mass_above, "rho_s d", pre + "integral of rho from the node up", c, 1);
  }
}

}  // namespace stripes::cg
