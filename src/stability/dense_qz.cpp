#include <algorithm>
#include <limits>
#include <stdexcept>

#include "stripes/stability/solvers.hpp"

extern "C" {
void dggev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda, double* b, const int* ldb,
            double* alphar, double* alphai, double* beta, double* vl, const int* ldvl, double* vr, const int* ldvr,
            double* work, const int* lwork, int* info);
void zggev_(const char* jobvl, const char* jobvr, const int* n, std::complex<double>* a, const int* lda,
            std::complex<double>* b, const int* ldb, std::complex<double>* alpha, std::complex<double>* beta,
            std::complex<double>* vl, const int* ldvl, std::complex<double>* vr, const int* ldvr,
            std::complex<double>* work, const int* lwork, double* rwork, int* info);
}

namespace stripes::stability {

Eigen::VectorXcd to_physical(const Operators& op, const Eigen::VectorXcd& x) {
  Eigen::VectorXcd q = op.scale.cwiseProduct(x);
  Eigen::Index imax = 0;
  q.cwiseAbs().maxCoeff(&imax);
  if (std::abs(q(imax)) > 0) q /= q(imax);
  return q;
}

namespace {
// Row equilibration of the pencil: each row of (A, B) divided by its largest entry. The eigenvalues
// and right eigenvectors are unchanged, but QZ's backward error is normwise, and the rows near the
// free surface (the sqrt map's metric 1/(2h(1 − ξ)) enters twice, O(n⁴) at the outermost nodes) would
// otherwise set ‖A‖ and swamp the bulk rows. Measured (jop2006 C, h = 20, 29.78°, k = 1.5, sqrt map):
// the stripe mode +1.00651e-3 read 1.0064994e-3 / 1.0016e-3 at degrees 134 / 169 without it,
// 1.0065122e-3 / 1.00660e-3 with it. LAPACK's own balancing (dggevx 'S', 'B') moved eigenvalues of the
// singular constraint block into the finite range instead.
template <class M>
void equilibrate_rows(M& a, M& b) {
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    const double r = std::max(a.row(i).cwiseAbs().maxCoeff(), b.row(i).cwiseAbs().maxCoeff());
    if (r > 0) a.row(i) /= r, b.row(i) /= r;
  }
}

// Finite eigenvalues only: |β| must not be negligible against the scale of the equilibrated B
// (every entry <= 1, the largest of a row that has one = 1).
bool finite(cplx alpha, double beta_abs) { return beta_abs > 1e-12 && std::isfinite(std::abs(alpha / beta_abs)); }
}  // namespace

std::vector<Eigenpair> solve_dense_qz(const Operators& op, bool vectors) {
  const int n = static_cast<int>(op.A.rows());
  std::vector<Eigenpair> out;
  const char jl = 'N', jr = vectors ? 'V' : 'N';
  int info = 0, one = 1;
  if (op.real) {
    Eigen::MatrixXd a = op.A.real(), b = op.B.real(), vr(n, vectors ? n : 1);
    equilibrate_rows(a, b);
    Eigen::VectorXd ar(n), ai(n), be(n);
    int lwork = -1;
    double wq;
    dggev_(&jl, &jr, &n, a.data(), &n, b.data(), &n, ar.data(), ai.data(), be.data(), nullptr, &one, vr.data(), &n,
           &wq, &lwork, &info);
    lwork = static_cast<int>(wq);
    std::vector<double> work(lwork);
    dggev_(&jl, &jr, &n, a.data(), &n, b.data(), &n, ar.data(), ai.data(), be.data(), nullptr, &one, vr.data(), &n,
           work.data(), &lwork, &info);
    if (info != 0) throw std::runtime_error("dggev failed, info = " + std::to_string(info));
    for (int j = 0; j < n; ++j) {
      const cplx alpha(ar(j), ai(j));
      if (!finite(alpha, std::abs(be(j)))) continue;
      Eigenpair e;
      e.sigma = alpha / be(j);
      if (vectors) {
        // Complex pairs are stored as (re, im) in consecutive columns.
        Eigen::VectorXcd x(n);
        if (ai(j) == 0.0) {
          x = vr.col(j).cast<cplx>();
        } else if (ai(j) > 0) {
          x = vr.col(j).cast<cplx>() + cplx(0, 1) * vr.col(j + 1).cast<cplx>();
        } else {
          x = vr.col(j - 1).cast<cplx>() - cplx(0, 1) * vr.col(j).cast<cplx>();
        }
        e.residual = relative_residual(op, e.sigma, x);
        e.q = to_physical(op, x);
      }
      out.push_back(std::move(e));
    }
  } else {
    Eigen::MatrixXcd a = op.A, b = op.B, vr(n, vectors ? n : 1);
    equilibrate_rows(a, b);
    Eigen::VectorXcd al(n), be(n);
    std::vector<double> rwork(8 * n);
    int lwork = -1;
    cplx wq;
    zggev_(&jl, &jr, &n, a.data(), &n, b.data(), &n, al.data(), be.data(), nullptr, &one, vr.data(), &n, &wq, &lwork,
           rwork.data(), &info);
    lwork = static_cast<int>(wq.real());
    std::vector<cplx> work(lwork);
    zggev_(&jl, &jr, &n, a.data(), &n, b.data(), &n, al.data(), be.data(), nullptr, &one, vr.data(), &n, work.data(),
           &lwork, rwork.data(), &info);
    if (info != 0) throw std::runtime_error("zggev failed, info = " + std::to_string(info));
    for (int j = 0; j < n; ++j) {
      if (!finite(al(j), std::abs(be(j)))) continue;
      Eigenpair e;
      e.sigma = al(j) / be(j);
      if (vectors) {
        e.residual = relative_residual(op, e.sigma, vr.col(j));
        e.q = to_physical(op, vr.col(j));
      }
      out.push_back(std::move(e));
    }
  }
  std::sort(out.begin(), out.end(), [](const Eigenpair& a, const Eigenpair& b) { return a.sigma.real() > b.sigma.real(); });
  return out;
}

}  // namespace stripes::stability
