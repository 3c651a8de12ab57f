// `stripes fit` on the fields of a tiny chute coarse-grained during `dem run`: the per-cell scatter
// (with the friction of a downslope flow positive and near tan theta), and a rheology block that a
// case reads as is (`stripes rheology` accepts it).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "../support/run_command.hpp"
#include "stripes/io/h5.hpp"

namespace fs = std::filesystem;
using namespace stripes;

namespace {

int sh(const std::string& args, const fs::path& log) {
  return std::system((std::string("OMP_NUM_THREADS=1 ") + STRIPES_BINARY + " " + args + " > " + log.string() + " 2>&1").c_str());
}

using stripes::test::slurp;

}  // namespace

TEST(FitCli, ScatterAndARheologyBlockACaseReads) {
  const fs::path dir = fs::temp_directory_path() / ("stripes_fit_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string kcase = std::string(STRIPES_SOURCE_DIR) + "/cases/dem_tiny.yaml";
  const std::string base = (dir / "base.h5").string(), run = (dir / "run.h5").string();
  ASSERT_EQ(sh("dem base " + kcase + " -output " + base, dir / "base.log"), 0) << slurp(dir / "base.log");
  ASSERT_EQ(sh("dem run " + kcase + " -dem_base_file " + base + " -output " + run +
                   " -dem_t_end 70 -cg_every 20 -cg_t_start 20 -cg_block_dt 5 -cg_kernel gaussian -cg_width_z 0.3",
               dir / "run.log"),
            0)
      << slurp(dir / "run.log");
  std::ofstream(dir / "fit.yaml") << "fit:\n  input: " << run << "\n  exclude_base: 1\n  exclude_top: 1.5\n";
  const std::string out = (dir / "fit.h5").string(), block = (dir / "rheology.yaml").string();
  ASSERT_EQ(sh("fit " + (dir / "fit.yaml").string() + " -output " + out + " -fit_yaml " + block +
                   " -fit_mu_law poly -fit_phi_law linear -fit_bootstrap 50",
               dir / "fit.log"),
            0)
      << slurp(dir / "fit.log");
  // The same single chute (I in ~0.26–0.45) does not fix the Jop law's mu_2 and I_0: refused with
  // exit 3 in one line, and nothing written.
  const std::string jop_out = (dir / "jop.h5").string(), jop_block = (dir / "jop.yaml").string();
  EXPECT_EQ(sh("fit " + (dir / "fit.yaml").string() + " -output " + jop_out + " -fit_yaml " + jop_block +
                   " -fit_mu_law jop -fit_bootstrap 50",
               dir / "jop.log"),
            3 << 8)
      << slurp(dir / "jop.log");
  const std::string jl = slurp(dir / "jop.log");
  EXPECT_NE(jl.find("the Jop fit"), std::string::npos) << jl;
  EXPECT_EQ(std::count(jl.begin(), jl.end(), '\n'), 1) << jl;
  EXPECT_FALSE(fs::exists(jop_out));
  EXPECT_FALSE(fs::exists(jop_block));
  const std::string y = slurp(block);
  for (const char* key : {"rheology:", "mu_law: poly", "mu_poly: ", "mu_range: ", "phi_law: linear", "phi_max: "})
    EXPECT_NE(y.find(key), std::string::npos) << key << "\n" << y;
  // the block is the fitted law: mu_poly and mu_range are /fit/mu_poly3's q and I-range at ten digits
  {
    io::H5File h(out, io::H5File::Mode::read);
    std::vector<double> want = h.read_doubles("/fit/mu_poly3/q");
    const double range[2] = {h.read_attr_double("/fit/mu_poly3", "I_min"), h.read_attr_double("/fit/mu_poly3", "I_max")};
    auto numbers = [&](const std::string& key) {
      const std::size_t at = y.find(key);
      std::vector<double> v;
      if (at == std::string::npos) return v;
      std::istringstream in(y.substr(at + key.size(), y.find('\n', at) - at - key.size()));
      for (std::string w; std::getline(in, w, ',');) v.push_back(std::strtod(w.c_str(), nullptr));
      return v;
    };
    auto ten = [](double x) {
      char b[32];
      std::snprintf(b, sizeof b, "%.10g", x);
      return std::strtod(b, nullptr);
    };
    const std::vector<double> got = numbers("mu_poly: "), got_range = numbers("mu_range: ");
    ASSERT_EQ(got.size(), want.size()) << y;
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(got[i], ten(want[i])) << i;
    ASSERT_EQ(got_range.size(), 2u) << y;
    for (int i = 0; i < 2; ++i) EXPECT_EQ(got_range[i], ten(range[i])) << i;
  }
  // a case made of the block alone is read by the rheology command
  ASSERT_EQ(sh("rheology " + block + " -flow_model C -output " + (dir / "r.h5").string(), dir / "r.log"), 0)
      << slurp(dir / "r.log");
  io::H5File f(out, io::H5File::Mode::read);
  const auto mu = f.read_doubles("/fit/cells/mu"), sel = f.read_doubles("/fit/cells/misalignment");
  const auto used = f.read_integers("/fit/cells/selected");
  double m = 0, mis = 0;
  int n = 0;
  for (std::size_t c = 0; c < mu.size(); ++c)
    if (used[c]) m += mu[c], mis += sel[c], ++n;
  ASSERT_GT(n, 10);
  m /= n, mis /= n;
  const double tan_t = std::tan(28.0 * 3.14159265358979323846 / 180);
  std::printf("fit cli: %d cells, mean mu %.4f (tan theta %.4f), mean misalignment %.2f deg\n", n, m, tan_t, mis);
  EXPECT_GT(m, 0.7 * tan_t);
  EXPECT_LT(m, 1.3 * tan_t);
  EXPECT_LT(mis, 30.0);
  // A time window (blocks of 5 from t = 20: mid-times ~22.5, 27.5, ...): [30, 50] keeps four blocks,
  // [60, 70] fewer than three (refused, exit 2).
  const std::string win = (dir / "win.h5").string();
  ASSERT_EQ(sh("fit " + (dir / "fit.yaml").string() + " -output " + win + " -fit_yaml " + (dir / "win.yaml").string() +
                   " -fit_mu_law poly -fit_bootstrap 20 -fit_t_from 30 -fit_t_to 50",
               dir / "win.log"),
            0)
      << slurp(dir / "win.log");
  {
    io::H5File w(win, io::H5File::Mode::read);
    EXPECT_EQ(w.read_attr_integer("/fit", "blocks"), 4);
    EXPECT_EQ(w.read_attr_double("/fit", "t_from"), 30.0);
  }
  EXPECT_EQ(sh("fit " + (dir / "fit.yaml").string() + " -output " + (dir / "w2.h5").string() + " -fit_t_from 60 -fit_t_to 70",
               dir / "w2.log"),
            2 << 8)
      << slurp(dir / "w2.log");
  EXPECT_NE(slurp(dir / "w2.log").find("in the time window"), std::string::npos) << slurp(dir / "w2.log");
  std::error_code ec;
  fs::remove_all(dir, ec);
}
