#pragma once
// What `dispersion`, `spectrum` and `onset` share: the resolution ladder of a problem, the
// classification and verdict tolerances, read under one prefix (the ladder itself:
// study::FlowProblem).
#include <string>

#include "command.hpp"
#include "problem.hpp"
#include "stripes/io/options.hpp"
#include "stripes/stability/dispersion.hpp"
#include "stripes/study/flow_problem.hpp"

namespace stripes::apps {

struct Spectral {
  std::vector<int> degrees;  // the ladder: check, main, raised...
  stability::DispersionSettings settings;
  study::Following follow;   // a ladder per k on the layer map that follows the surface layer
};

// Reads -<prefix>check_degree, -<prefix>max_degree, -<prefix>auto and the tolerances from the open
// block `o` (prefix e.g. "dispersion_"); the ladder is built after options are checked.
void read_spectral(io::Options& o, const std::string& prefix, const Problem& p, Spectral& s);
// "stable" / "unstable" / ... with the reason when there is one.
std::string verdict_words(const stability::Point& pt);

}  // namespace stripes::apps
