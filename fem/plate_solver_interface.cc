// The top face as the coupling's interface mesh: its Q2 nodes, their z dofs, nodal loads in
// and nodal motion out. The exchange maps points to these nodes on its side (coupling/), once
// per step, instead of a RemotePointEvaluation per step here.
#include <deal.II/dofs/dof_tools.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "plate_solver.h"

namespace softimpact::fem {
using namespace dealii;

namespace {
// Index of the node coordinate nearest x on a row of vertices and midpoints.
unsigned int node_index(const std::vector<double>& v, double x) {
  unsigned int best = 0;
  double gap = INFINITY;
  for (unsigned int k = 0; k + 1 < 2 * v.size(); ++k) {
    const double c = k % 2 == 0 ? v[k / 2] : 0.5 * (v[k / 2] + v[k / 2 + 1]);
    if (std::abs(c - x) < gap) {
      gap = std::abs(c - x);
      best = k;
    }
  }
  if (gap > 1e-9 * (v.back() - v.front()))
    throw std::logic_error("top face: a support point is not on the face's Q2 grid");
  return best;
}
} // namespace

void PlateSolver::index_top_face() {
  std::map<types::global_dof_index, Point3> support;
  DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support);
  const IndexSet z_dofs =
      DoFTools::extract_dofs(dof_handler_, fe_.component_mask(FEValuesExtractors::Scalar(2)));
  const unsigned int nx = 2 * (top_xv_.size() - 1) + 1;
  const double tol = 1e-9 * prm_.thickness;
  top_dofs_.clear();
  top_nodes_.clear();
  for (const auto& [dof, p] : support) {
    if (!owned_.is_element(dof) || !z_dofs.is_element(dof) || std::abs(p[2]) > tol)
      continue;
    top_dofs_.push_back(dof);
    top_nodes_.push_back(node_index(top_yv_, p[1]) * nx + node_index(top_xv_, p[0]));
  }
}

void PlateSolver::set_top_face_load(const std::vector<double>& fz) {
  const std::size_t nodes = (2 * top_xv_.size() - 1) * (2 * top_yv_.size() - 1);
  if (fz.size() != nodes)
    throw std::invalid_argument("set_top_face_load: one force per top-face node is needed");
  point_load_ = 0; // sized at setup: no vector is made per step
  for (std::size_t k = 0; k < top_dofs_.size(); ++k)
    point_load_[top_dofs_[k]] = fz[top_nodes_[k]];
  point_load_.compress(VectorOperation::insert);
}

void PlateSolver::top_face_motion(std::vector<double>& w, std::vector<double>& w_dot) const {
  const std::size_t nodes = (2 * top_xv_.size() - 1) * (2 * top_yv_.size() - 1);
  std::vector<double> both(2 * nodes, 0.0);
  for (std::size_t k = 0; k < top_dofs_.size(); ++k) {
    both[top_nodes_[k]] = u_[top_dofs_[k]];
    both[nodes + top_nodes_[k]] = v_[top_dofs_[k]];
  }
  // Each dof is owned by one rank: the sum puts every node's value on every rank.
  std::vector<double> all(2 * nodes);
  Utilities::MPI::sum(both, comm_, all);
  w.assign(all.begin(), all.begin() + nodes);
  w_dot.assign(all.begin() + nodes, all.end());
}

} // namespace softimpact::fem
