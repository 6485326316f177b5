#pragma once
// Where the explicit exchange fails: a face that answers a load within its step without
// inertia, as the modal rung's residual flexibility G does. At one DEM step per face step the
// grains meet, at step n, the face moved by G times the load of its last step, the mean of the
// forces of steps n - 1 and n - 2. Grains held still on it with contact stiffnesses
// K = sum_c k_c N_c N_c^T (N_c: the face's shape functions at contact c) iterate their force
// as f_n = K (delta - G (f_{n-1} + f_{n-2}) / 2), whose modes grow as
// lambda^2 + (rho / 2) (lambda + 1) = 0, rho an eigenvalue of K G: |lambda|^2 = rho / 2, so the
// exchange diverges once the largest, the exchange number, passes 2 (docs/coupling.md: the
// edge measured for one grain, several, and the bag).
//
// Relaxing the face's answer, its load L~ moved towards the load L by a fraction beta a step
// (L~ += beta (L - L~)), turns the iteration into
// lambda^2 - (1 - beta - beta rho / 2) lambda + beta rho / 2 = 0: stable while beta rho < 2.
#include "coupling/elastic_body.h"
#include "dem/state_stream.h"

#include <vector>

namespace softimpact::coupling {

constexpr double exchange_edge = 2.0;
// A face relaxes its answer once the exchange number passes this, with beta = onset / rho:
// half the edge, a margin for an estimate that trails a contact set that grows.
constexpr double relaxation_onset = 1.0;

// The exchange number of the contacts on a face, by power iteration on K G from the last
// step's vector (the contacts change little from one step to the next): a few products on the
// nodes the contacts touch, each step.
class ExchangeNumber {
public:
  // flexibility: nodes x nodes, G(i, j) at [j * nodes + i] [m/N]; contacts on `mesh` [m],
  // stiffness [N/m]. Returns the estimate after `iterations` products.
  double update(const InterfaceMesh& mesh, const std::vector<double>& flexibility,
                const std::vector<FaceContact>& contacts, int iterations = 3);
  double value() const { return rho_; }
  void save_state(dem::StateWriter& w) const;
  void restore_state(dem::StateReader& r);

private:
  std::vector<double> x_, g_, y_; // x_: the iteration's vector, on every node
  std::vector<InterfaceMesh::Stencil> stencils_;
  std::vector<std::uint32_t> touched_;
  std::vector<char> is_touched_;
  double rho_ = 0;
};

} // namespace softimpact::coupling
