// mesh_benchmark: wall time and peak memory of generateMesh (gmsh meshing of the half
// block, extraction, orientation, mirroring) from coarse meshes up to the paper's
// dx = H/48, for the paper's grooved design (L=4, W=H=1, nx=3, phi=0.5, d=0.5) and the
// flat block (2.65 million tetrahedra at H/48). Targets: under 30 s and 4 GiB.
//
//   mesh_benchmark             # medians of 5 runs (3 at H/48)
//   mesh_benchmark --write DIR # also time meshStats and writeMsh (4.1) at H/48
//
// Each run is a forked child, so ru_maxrss is that run's own peak.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "groove/geometry/generator.hpp"
#include "groove/geometry/mesh_stats.hpp"
#include "groove/geometry/msh_io.hpp"

namespace {

struct Run {
  double mesh_s = 0, stats_s = 0, write_s = 0, peak_mib = 0, quality = 0;
  long tets = 0, nodes = 0;
};

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One measurement in a child process; the parent reads the result from a pipe.
Run measure(const groove::GrooveDesign& g, const groove::MeshOptions& o, const std::string& out) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    Run r;
    auto t0 = std::chrono::steady_clock::now();
    const groove::Mesh m = groove::generateMesh(g, o);
    r.mesh_s = seconds(t0);
    t0 = std::chrono::steady_clock::now();
    const groove::MeshStats s = groove::meshStats(m);
    r.stats_s = seconds(t0);
    if (!out.empty()) {
      t0 = std::chrono::steady_clock::now();
      groove::writeMsh(m, out);
      r.write_s = seconds(t0);
    }
    r.tets = s.tets;
    r.nodes = s.nodes;
    r.quality = s.min_quality;
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    r.peak_mib = u.ru_maxrss / 1024.0;  // KiB on Linux
    if (write(fd[1], &r, sizeof r) != sizeof r) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  Run r;
  if (read(fd[0], &r, sizeof r) != sizeof r) std::fprintf(stderr, "run failed\n");
  close(fd[0]);
  waitpid(pid, nullptr, 0);
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::string write_dir;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--write") == 0) write_dir = argv[i + 1];

  groove::GrooveDesign grooved;  // the paper's defaults
  groove::GrooveDesign flat;
  flat.phi = 0.0;
  flat.depth = 0.0;

  std::printf("%-8s %6s %10s %9s %5s %9s %9s %9s %8s %8s\n", "design", "H/dx", "tets", "nodes",
              "runs", "mesh_s", "stats_s", "peak_MiB", "quality", "write_s");
  for (const auto& [name, g] : {std::pair{"grooved", grooved}, std::pair{"flat", flat}}) {
    for (int per_h : {12, 24, 48}) {
      groove::MeshOptions o;
      o.dx = 1.0 / per_h;
      const int runs = per_h == 48 ? 3 : 5;
      std::vector<double> mesh_s, stats_s, peak;
      Run last;
      for (int k = 0; k < runs; ++k) {
        last = measure(g, o, "");
        mesh_s.push_back(last.mesh_s);
        stats_s.push_back(last.stats_s);
        peak.push_back(last.peak_mib);
      }
      double write_s = 0.0;
      if (per_h == 48 && !write_dir.empty())
        write_s = measure(g, o, write_dir + "/bench_" + name + ".msh").write_s;
      std::printf("%-8s %6d %10ld %9ld %5d %9.3f %9.3f %9.1f %8.4f %8.2f\n", name, per_h, last.tets,
                  last.nodes, runs, median(mesh_s), median(stats_s), median(peak), last.quality, write_s);
      std::fflush(stdout);
    }
  }

  // What grading buys at the paper's finest cells (dx = H/48 at contact and plate
  // edge); x stays uniform, so uncapped growth makes needles (see quality).
  for (double cap : {0.0, 4.0 / 48}) {
    groove::MeshOptions graded;
    graded.dx = 1.0 / 48;
    graded.grading = 1.1;
    graded.dx_max = cap;
    std::vector<double> mesh_s, peak;
    Run last;
    for (int k = 0; k < 3; ++k) {
      last = measure(grooved, graded, "");
      mesh_s.push_back(last.mesh_s);
      peak.push_back(last.peak_mib);
    }
    std::printf("%-8s %6d %10ld %9ld %5d %9.3f %9.3f %9.1f %8.4f   grading 1.1, dx_max %s\n",
                "grooved", 48, last.tets, last.nodes, 3, median(mesh_s), last.stats_s, median(peak),
                last.quality, cap > 0 ? "4 dx" : "none");
  }
  return 0;
}
