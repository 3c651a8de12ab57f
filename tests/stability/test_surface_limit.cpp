#include <gtest/gtest.h>
#include <cstdio>
#include "stripes/stability/surface_limit.hpp"
#include "support.hpp"
namespace stripes {
namespace {
TEST(SurfaceLimit, Explore) {
  for (double mub : {0.0, 1.0}) {
    auto ph = test::dense_c(29.9, mub);
    const auto c = stability::surface_layer_coefficients(ph);
    const auto r = stability::surface_limit(c);
    std::printf("mub %g: %s order %g\n", mub, r.reason.c_str(), r.observed_order);
    for (double x : r.s0_by_degree) std::printf(" %.14g", x);
    std::printf("\n");
    const double ref = stability::half_line_eigenvalues(c, 0.0, 96, 1.5)[0].real();
    for (int n : {12, 16, 20, 24, 28, 32, 40, 48, 56, 64})
      std::printf("  n %d err %.3e\n", n, stability::half_line_eigenvalues(c, 0.0, n, 1.5)[0].real() - ref);
  }
  for (double mub : {0.0, 1.0})
  for (double th : {29.70, 29.74, 29.76, 29.77, 29.78, 29.79, 29.80, 29.82, 29.85}) {
    auto ph = test::dense_c(th, mub);
    const auto c = stability::surface_layer_coefficients(ph);
    std::printf("mub %g theta %g:", mub, th);
    for (int n : {56, 80, 112, 160}) {
      const auto ev = stability::half_line_eigenvalues(c, 0.0, n, 1.5);
      std::printf(" [%d] %.10g %.3g", n, ev[0].real(), ev[1].real());
    }
    std::printf("\n");
  }
}
}  // namespace
}  // namespace stripes
