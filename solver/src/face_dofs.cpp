#include "face_dofs.hpp"

namespace groove::detail {

FaceDofs::FaceDofs(const BlockModel& block) : block_(block) {
  // The face: every contact node's tangential dofs (those the symmetry face does
  // not fix) and its u_z. It trails the factorization whatever the contact state.
  const int ndof = block.numDofs();
  const auto& mask = block.constraintMask();
  const auto& c = block.contact();
  const int nn = int(c.nodes.size());
  tslot_face.assign(2 * nn, -1);
  zface.assign(nn, -1);
  std::vector<char> on_face(ndof, 0);
  for (int i = 0; i < nn; ++i)
    for (int k = 0; k < 2; ++k) {
      const int dof = 3 * c.nodes[i] + k;
      if (mask[dof] != DofConstraint::Free) continue;
      tslot_face[2 * i + k] = int(face.size());
      face.push_back(dof);
      face_node.push_back(i);
      on_face[dof] = 1;
    }
  for (int i = 0; i < nn; ++i) {
    const int dof = 3 * c.nodes[i] + 2;
    zface[i] = int(face.size());
    face.push_back(dof);
    face_node.push_back(i);
    on_face[dof] = 1;
  }
  for (int d = 0; d < ndof; ++d)
    if (mask[d] == DofConstraint::Free && !on_face[d]) bulk.push_back(d);
  node_xy.resize(nn, 2);
  for (int i = 0; i < nn; ++i) node_xy.row(i) = block.mesh().nodes.row(c.nodes[i]).head<2>();
}

void FaceDofs::classify(const std::vector<Gap>& state) {
  // Known velocities: plate y, symmetry x, u_z of closed contact nodes. The face
  // unknowns x: the tangential dofs and u_z of the open nodes.
  gap = state;
  const int ndof = block_.numDofs(), nn = nodes();
  const auto& mask = block_.constraintMask();
  known.clear();
  for (int d = 0; d < ndof; ++d)
    if (mask[d] != DofConstraint::Free) known.push_back(d);
  for (int i = 0; i < nn; ++i)
    if (!open(i)) known.push_back(face[zface[i]]);
  xface.clear();
  xslot.assign(face.size(), -1);
  for (std::size_t j = 0; j < face.size(); ++j) {
    const bool z = int(j) == zface[face_node[j]];
    if (z && !open(face_node[j])) continue;
    xslot[j] = int(xface.size());
    xface.push_back(int(j));
  }
  tslot.assign(2 * nn, -1);
  for (int i = 0; i < 2 * nn; ++i)
    if (tslot_face[i] >= 0) tslot[i] = xslot[tslot_face[i]];
  gz_row.assign(xface.size(), -1);
  for (std::size_t a = 0; a < xface.size(); ++a)
    if (xface[a] != zface[face_node[xface[a]]]) gz_row[a] = face_node[xface[a]];
  key.resize(nn);
  for (int i = 0; i < nn; ++i) key[i] = char(gap[i]);
}

}  // namespace groove::detail
