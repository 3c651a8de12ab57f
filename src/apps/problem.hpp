#pragma once
// The flow a command works on, read from the options database: physics, root branch, the main
// column and the base state solved on it (study/flow_problem.hpp).
#include "command.hpp"
#include "stripes/io/h5.hpp"
#include "stripes/study/flow_problem.hpp"

namespace stripes::apps {

using Problem = study::SteadyFlow;
using study::Solved;
using study::solve_at_degree;
using study::solve_on;

// Reads -flow_*, -rheology_*, -column_*, -base_branch; throws InputError / NoSolution. With -help
// only the physics is set (nothing solved).
Problem read_problem(const Context& ctx);

void print_base(const Problem& p);
// The /base group (profiles at nodes and flux points, headline attributes, every root).
void write_base(io::H5File& f, const Problem& p);

inline std::vector<double> to_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace stripes::apps
