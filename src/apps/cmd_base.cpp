// stripes base <case>: the steady base state.
#include <cstdio>

#include "command.hpp"
#include "problem.hpp"
#include "stripes/io/csv.hpp"
#include "stripes/io/h5.hpp"

namespace stripes::apps {
namespace {

int run(Context& ctx) {
  Problem p = read_problem(ctx);
  ctx.check_options(true);
  if (ctx.help) return 0;
  ctx.check_options(false);
  if (ctx.rank == 0) print_base(p);
  if (ctx.rank != 0) return 0;
  io::H5File f(ctx.output_path, io::H5File::Mode::create);
  io::write_provenance(f, {ctx.command, ctx.case_file});
  write_base(f, p);
  f.commit();
  if (!ctx.csv_path.empty()) {
    io::Csv csv(ctx.csv_path, {"I_theta", "phi", "surface_velocity", "mean_velocity", "froude"});
    csv.row({p.branch.I_theta, p.main.base.phi_mean, p.main.base.surface_velocity, p.main.base.mean_velocity,
             p.main.base.froude});
    csv.commit();
  }
  std::printf("wrote %s\n", ctx.output_path.c_str());
  return 0;
}

const Command reg{"base", "steady base state of the inclined layer (PETSc SNES)", &run,
                  {"flow_", "rheology_", "column_", "base_"}, Outputs::h5_csv};

}  // namespace
}  // namespace stripes::apps
