#pragma once
// The flat block's half model on the z-graded mesh family of the fine-mesh
// benchmarks: face cells H/div in x and y, cells growing by 1.2 in z up to H/4.
#include "groove/geometry/generator.hpp"
#include "groove/solver/block.hpp"

inline groove::BlockModel zGradedFlatBlock(int div) {
  using namespace groove;
  GrooveDesign g;
  g.phi = 0;
  MeshOptions mo;
  mo.dx = 1.0 / div;
  mo.half = true;
  mo.grading = 1.2;
  mo.dx_max = 0.25;
  mo.uniform_y = true;
  return BlockModel(generateMesh(g, mo), g, Material{}, Friction{}, Loading{});
}
