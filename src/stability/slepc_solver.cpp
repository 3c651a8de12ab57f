#include <slepceps.h>

#include <algorithm>
#include <stdexcept>

#include "stripes/io/petsc.hpp"
#include "stripes/stability/solvers.hpp"

namespace stripes::stability {
namespace {

using io::petsc_check;
using OwnedMat = io::Owned<Mat, MatDestroy>;
using OwnedVec = io::Owned<Vec, VecDestroy>;
using OwnedEps = io::Owned<EPS, EPSDestroy>;

// Sparse copy of a dense real matrix (the spectral column blocks are dense, the coupling between
// blocks and the boundary rows are not).
OwnedMat to_aij(const Eigen::MatrixXd& M) {
  const PetscInt n = M.rows();
  std::vector<PetscInt> nnz(n);
  for (PetscInt i = 0; i < n; ++i) nnz[i] = (M.row(i).array() != 0.0).count();
  OwnedMat A;
  petsc_check(MatCreateSeqAIJ(PETSC_COMM_SELF, n, n, 0, nnz.data(), A.out()), "MatCreateSeqAIJ");
  for (PetscInt i = 0; i < n; ++i)
    for (PetscInt j = 0; j < n; ++j)
      if (M(i, j) != 0.0) petsc_check(MatSetValue(A, i, j, M(i, j), INSERT_VALUES), "MatSetValue");
  petsc_check(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY), "assembly");
  petsc_check(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY), "assembly");
  return A;
}

// Small operators (the 1-D columns: a few hundred unknowns, spectral blocks nearly dense) are
// factorised densely with LAPACK's pivoted LU inside PETSc; sparse LU with MUMPS pays off only for
// large, genuinely sparse operators.
constexpr Eigen::Index kDenseLimit = 1500;

OwnedMat to_dense(const Eigen::MatrixXd& M) {
  const PetscInt n = M.rows();
  OwnedMat A;
  petsc_check(MatCreateSeqDense(PETSC_COMM_SELF, n, n, nullptr, A.out()), "MatCreateSeqDense");
  PetscScalar* a;
  petsc_check(MatDenseGetArray(A, &a), "MatDenseGetArray");
  Eigen::Map<Eigen::MatrixXd>(a, n, n) = M;  // both column major
  petsc_check(MatDenseRestoreArray(A, &a), "MatDenseRestoreArray");
  petsc_check(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY), "assembly");
  petsc_check(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY), "assembly");
  return A;
}

// Complex A x = σ B x as the real problem [Ar −Ai; Ai Ar] y = σ [Br −Bi; Bi Br] y, whose spectrum is
// spec ∪ conj(spec); an eigenvector y = [y1; y2] of the real form belongs to σ exactly when
// x = y1 + i y2 is non-zero (for the conjugate copies y2 = i y1 and x vanishes).
Eigen::MatrixXd real_form(const Eigen::MatrixXcd& M) {
  const Eigen::Index n = M.rows();
  Eigen::MatrixXd R(2 * n, 2 * n);
  R << M.real(), -M.imag(), M.imag(), M.real();
  return R;
}

}  // namespace

std::vector<Eigenpair> solve_slepc(const Operators& op, const SlepcSettings& s) {
  const bool real = op.real;
  const Eigen::Index n = op.A.rows();
  const Eigen::MatrixXd Ar = real ? Eigen::MatrixXd(op.A.real()) : real_form(op.A);
  const Eigen::MatrixXd Br = real ? Eigen::MatrixXd(op.B.real()) : real_form(op.B);
  const bool dense = !s.sparse_lu && Ar.rows() <= kDenseLimit;
  const OwnedMat A = dense ? to_dense(Ar) : to_aij(Ar);
  const OwnedMat B = dense ? to_dense(Br) : to_aij(Br);
  OwnedEps eps;
  ST st;
  KSP ksp;
  PC pc;
  petsc_check(EPSCreate(PETSC_COMM_SELF, eps.out()), "EPSCreate");
  petsc_check(EPSSetOperators(eps, A, B), "EPSSetOperators");
  petsc_check(EPSSetProblemType(eps, EPS_GNHEP), "EPSSetProblemType");
  petsc_check(EPSSetType(eps, EPSKRYLOVSCHUR), "EPSSetType");
  petsc_check(EPSSetDimensions(eps, real ? s.nev : 2 * s.nev, PETSC_DEFAULT, PETSC_DEFAULT), "EPSSetDimensions");
  petsc_check(EPSSetTolerances(eps, s.tol, 500), "EPSSetTolerances");
  petsc_check(EPSSetTarget(eps, s.target.real()), "EPSSetTarget");
  petsc_check(EPSSetWhichEigenpairs(eps, EPS_TARGET_MAGNITUDE), "EPSSetWhichEigenpairs");
  petsc_check(EPSGetST(eps, &st), "EPSGetST");
  petsc_check(STSetType(st, STSINVERT), "STSetType");
  petsc_check(STGetKSP(st, &ksp), "STGetKSP");
  petsc_check(KSPSetType(ksp, KSPPREONLY), "KSPSetType");
  petsc_check(KSPGetPC(ksp, &pc), "KSPGetPC");
  petsc_check(PCSetType(pc, PCLU), "PCSetType");
  petsc_check(PCFactorSetMatSolverType(pc, dense ? MATSOLVERPETSC : MATSOLVERMUMPS), "PCFactorSetMatSolverType");
  if (s.from_options) petsc_check(EPSSetFromOptions(eps), "EPSSetFromOptions");
  petsc_check(EPSSolve(eps), "EPSSolve");

  PetscInt nconv = 0;
  petsc_check(EPSGetConverged(eps, &nconv), "EPSGetConverged");
  OwnedVec xr, xi;
  petsc_check(MatCreateVecs(A, xr.out(), nullptr), "MatCreateVecs");
  petsc_check(VecDuplicate(xr, xi.out()), "VecDuplicate");
  std::vector<Eigenpair> out;
  for (PetscInt i = 0; i < nconv; ++i) {
    PetscScalar kr, ki;
    petsc_check(EPSGetEigenpair(eps, i, &kr, &ki, xr, xi), "EPSGetEigenpair");
    const PetscScalar *ar, *ai;
    petsc_check(VecGetArrayRead(xr, &ar), "VecGetArrayRead");
    petsc_check(VecGetArrayRead(xi, &ai), "VecGetArrayRead");
    const Eigen::Index m = real ? n : 2 * n;
    Eigen::VectorXcd y(m);
    for (Eigen::Index j = 0; j < m; ++j) y(j) = cplx(ar[j], ki != 0.0 ? ai[j] : 0.0);
    petsc_check(VecRestoreArrayRead(xr, &ar), "VecRestoreArrayRead");
    petsc_check(VecRestoreArrayRead(xi, &ai), "VecRestoreArrayRead");
    Eigenpair e;
    e.sigma = cplx(kr, ki);
    Eigen::VectorXcd x = real ? y : Eigen::VectorXcd(y.head(n) + cplx(0, 1) * y.tail(n));
    if (!real && x.norm() < 1e-6 * y.norm()) continue;  // conjugate copy
    e.residual = relative_residual(op, e.sigma, x);
    e.q = to_physical(op, x);
    out.push_back(std::move(e));
  }
  std::sort(out.begin(), out.end(), [](const Eigenpair& a, const Eigenpair& b) { return a.sigma.real() > b.sigma.real(); });
  return out;
}

}  // namespace stripes::stability
