// Benchmark: the linear algebra of the implicit integrator, side by side on the
// same iteration matrix A = M + d C + d^2 K (d = 0.05 eta_t/E1, a typical step
// in sticking phases) of the default grooved design, half model, at several dx:
//   * Eigen simplicial LDL^T of A_bb, and S by solves with every column of A_bc;
//   * CHOLMOD supernodal LL^T of A_bb (Eigen's wrapper), S the same way;
//   * SchurFactor: one CHOLMOD factorization of [b, c, z] with the face last, S
//     read off the factor (what the integrator uses);
//   * preconditioned CG (incomplete Cholesky) for one solve with A_bb, to 1e-10.
// Time (median of 3) and factor memory; the solve column is one A_bb solve.
//   ./build/bench/linear_solver_benchmark [H/dx ...]
#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <vector>

#include "groove/core/parameter.hpp"
#include "groove/geometry/generator.hpp"
#include "groove/solver/block.hpp"
#include "groove/solver/schur_factor.hpp"
#include "bench_util.hpp"
#include "iteration_matrix.hpp"

using namespace groove;
using SpMat = Eigen::SparseMatrix<double>;

int main(int argc, char** argv) {
  const std::vector<int> divs = divisions(argc, argv, {12, 16, 24});
  std::printf("default design (phi = d = 0.5, n_x = 3), half model; seconds, median of 3\n");
  std::printf("%5s %7s %5s | %-27s | %-27s | %-18s | %-14s\n", "H/dx", "n_b", "n_c",
              "LDLT: factor  S  MiB", "CHOLMOD: factor  S  MiB", "Schur: all  MiB", "PCG solve its");
  for (int div : divs) {
    GrooveDesign g;
    MeshOptions mo;
    mo.dx = 1.0 / div;
    mo.half = true;
    Mesh mesh;
    try {
      mesh = generateMesh(g, mo);
    } catch (const ParameterError& e) {  // e.g. H/8: the default design's pillars need dx <= H/12
      std::fprintf(stderr, "H/dx = %d: %s\n", div, e.what());
      return 2;
    }
    const BlockModel b(std::move(mesh), g, Material{}, Friction{}, Loading{});
    const int n = b.numDofs();
    const SpMat A = iterationMatrix(b);
    // dof classes as the integrator sets them: known, bulk, tangential contact, contact z
    std::vector<char> kind(n, 'b');
    for (int i = 0; i < n; ++i)
      if (b.constraintMask()[i] != DofConstraint::Free) kind[i] = 'k';
    for (int node : b.contact().nodes) {
      kind[3 * node + 2] = 'z';
      for (int k = 0; k < 2; ++k)
        if (kind[3 * node + k] != 'k') kind[3 * node + k] = 'c';
    }
    std::vector<int> bmap(n, -1), cmap(n, -1), tmap(n, -1);
    int nb = 0, nc = 0, nz = 0;
    for (int i = 0; i < n; ++i) {
      if (kind[i] == 'b') bmap[i] = nb++;
      if (kind[i] == 'c') cmap[i] = nc++;
      if (kind[i] == 'z') ++nz;
    }
    int nt = 0;
    for (int i = 0; i < n; ++i) if (kind[i] == 'b') tmap[i] = nt++;
    for (int i = 0; i < n; ++i) if (kind[i] == 'c') tmap[i] = nt++;
    for (int i = 0; i < n; ++i) if (kind[i] == 'z') tmap[i] = nt++;
    const SpMat Abb = sub(A, bmap, nb, bmap, nb), Abc = sub(A, bmap, nb, cmap, nc);
    const SpMat Abcz = sub(A, tmap, nt, tmap, nt);
    const Eigen::MatrixXd Abcd(Abc);
    const Eigen::VectorXd r = Eigen::VectorXd::Random(nb);

    Eigen::SimplicialLDLT<SpMat> ldlt;
    const double t_ldlt = seconds([&] { ldlt.compute(Abb); });
    const double s_ldlt = seconds([&] { Eigen::MatrixXd X = ldlt.solve(Abcd); }, 1);
    const double m_ldlt = (ldlt.matrixL().nestedExpression().nonZeros() * 12.0) / (1 << 20);
    const double solve_ldlt = seconds([&] { Eigen::VectorXd x = ldlt.solve(r); });

    Eigen::CholmodSupernodalLLT<SpMat> chol;
    const double t_chol = seconds([&] { chol.compute(Abb); });
    const double s_chol = seconds([&] { Eigen::MatrixXd X = chol.solve(Abcd); }, 1);
    const double m_chol = chol.cholmod().lnz * 8.0 / (1 << 20);
    const double solve_chol = seconds([&] { Eigen::VectorXd x = chol.solve(r); });

    detail::SchurFactor sf;
    const double t_schur = seconds([&] { sf.compute(Abcz, nb); });
    const double m_schur = sf.factorNonZeros() * 8.0 / (1 << 20);
    const double solve_schur = seconds([&] { Eigen::VectorXd x = sf.solveLeading(r); });
    // The same Schur complement both ways (an independent check of SchurFactor).
    Eigen::MatrixXd X = chol.solve(Abcd);
    const Eigen::MatrixXd S_ref = Eigen::MatrixXd(sub(A, cmap, nc, cmap, nc)) - Abcd.transpose() * X;
    const double s_err = (sf.schur().topLeftCorner(nc, nc) - S_ref).norm() / S_ref.norm();
    const double x_err = (sf.solveLeading(r) - chol.solve(r)).norm() / chol.solve(r).norm();

    Eigen::ConjugateGradient<SpMat, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>> cg;
    cg.setTolerance(1e-10);
    const double t_cg = seconds([&] {
      cg.compute(Abb);
      Eigen::VectorXd x = cg.solve(r);
    });
    std::printf("%5d %7d %5d | %7.3f %8.2f %7.1f    | %7.3f %8.2f %7.1f    | %7.3f %7.1f   | %7.3f %5ld\n",
                div, nb, nc, t_ldlt, s_ldlt, m_ldlt, t_chol, s_chol, m_chol, t_schur, m_schur,
                t_cg, long(cg.iterations()));
    std::printf("      one A_bb solve: LDLT %.4f s, CHOLMOD %.4f s, Schur %.4f s; "
                "|S_schur - S_chol|/|S| = %.1e, |x_schur - x_chol|/|x| = %.1e (n_z = %d)\n",
                solve_ldlt, solve_chol, solve_schur, s_err, x_err, nz);
  }
}
