// FEM core layer timings: assembly of K and C, and the matrix-free internal force
// f_int(u, v) = K u + C v that the explicit reference integrator calls every step,
// next to the sparse products K u + C v it replaces. 1 thread vs 2 threads, medians of 5.
//
// Sample run (the default design L = 4, W = H = 1, n_x = 3, phi = 0.5, d = 0.5):
//   build/bench/fem_assembly_benchmark            # dx = H/12, H/16, H/24, H/32
//   build/bench/fem_assembly_benchmark 8 16       # chosen H/dx only
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <vector>

#include "groove/core/design.hpp"
#include "groove/geometry/generator.hpp"
#include "groove/solver/fem/assembly.hpp"
#include "groove/solver/fem/kelvin_voigt.hpp"

using namespace groove;
using Clock = std::chrono::steady_clock;

namespace {
// Median over 5 runs of the seconds per call of f; each run repeats f for >= 0.1 s.
double median5(const std::function<void()>& f) {
  std::vector<double> t;
  for (int r = 0; r < 5; ++r) {
    int calls = 0;
    const auto t0 = Clock::now();
    double s = 0.0;
    do {
      f();
      ++calls;
      s = std::chrono::duration<double>(Clock::now() - t0).count();
    } while (s < 0.1);
    t.push_back(s / calls);
  }
  std::sort(t.begin(), t.end());
  return t[2];
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<int> divisions = {12, 16, 24, 32};  // H/8 cannot mesh: pillars need >= 2 dx
  if (argc > 1) divisions.assign(argc - 1, 0);
  for (int i = 1; i < argc; ++i) divisions[i - 1] = std::atoi(argv[i]);
  const GrooveDesign design;  // L = 4, W = H = 1, nx = 3, phi = 0.5, d = 0.5
  const Material material;    // paper values
  std::printf("groove FEM core benchmark: default design, full mesh, median of 5; max threads %d\n",
              omp_get_max_threads());
  std::printf("%6s %8s %8s | %-26s | %-26s | %-26s | %-26s\n", "H/dx", "nodes", "tets", "geometry ms (1t 2t x)",
              "assemble K+C ms (1t 2t x)", "f_int ns/node (1t 2t x)", "K u + C v ns/node (1t 2t x)");
  for (int div : divisions) {
    MeshOptions opt;
    opt.dx = design.H / div;
    Mesh mesh;
    try {
      mesh = generateMesh(design, opt);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "H/%d: %s\n", div, e.what());
      return 2;
    }
    const int nn = mesh.numNodes();
    double geo[2], asm_[2], fint[2], spmv[2];
    for (int k = 0; k < 2; ++k) {
      omp_set_num_threads(k + 1);
      geo[k] = median5([&] { fem::Tet4Mesh g(mesh); });
      const fem::KelvinVoigt kv(mesh, material);
      asm_[k] = median5([&] {
        const fem::SparseMatrix K = kv.stiffness();
        const fem::SparseMatrix C = kv.viscosity();
      });
      const Eigen::VectorXd u = Eigen::VectorXd::Random(kv.numDofs());
      const Eigen::VectorXd v = Eigen::VectorXd::Random(kv.numDofs());
      Eigen::VectorXd f(kv.numDofs());
      fint[k] = median5([&] { kv.internalForce(u, v, f); });
      const fem::SparseMatrix K = kv.stiffness(), C = kv.viscosity();
      spmv[k] = median5([&] { f.noalias() = K * u + C * v; });  // Eigen: serial for col-major
    }
    auto row = [](const double* t, double scale) {
      static char buf[4][64];
      static int i = 0;
      i = (i + 1) % 4;
      std::snprintf(buf[i], sizeof buf[i], "%8.3g %8.3g %6.2fx", t[0] * scale, t[1] * scale, t[0] / t[1]);
      return buf[i];
    };
    std::printf("%6d %8d %8d | %-26s | %-26s | %-26s | %-26s\n", div, nn, mesh.numTets(), row(geo, 1e3),
                row(asm_, 1e3), row(fint, 1e9 / nn), row(spmv, 1e9 / nn));
    std::fflush(stdout);
  }
  return 0;
}
