#pragma once
// The modal rung: a plate reduced on its top face to its modes below a cut-off and the
// residual flexibility of the modes above it (the mode-acceleration method). A load f on the
// face's nodes moves them by w = sum_i shape_i q_i + G f; each mode is an oscillator
// q_i'' + omega_i^2 q_i = shape_i . f, integrated exactly for a load held over the step, and the
// modes above the cut-off answer quasi-statically (massless), through G. The reduction is
// made once (fem::PlateModel::top_face_modes); a step is then a few dense products on the
// face's nodes, with no solve. Plain C++: a test can give it any modes.
//
// The quasi-static part answers within the step, without inertia, which the explicit exchange
// with stiff grains cannot follow (coupling/exchange_stability.h): given the grains' contacts,
// the body estimates their exchange number rho and, past relaxation_onset, relaxes the load G
// answers (L~ += beta (f - L~), beta = onset / rho): a lag of a few steps where the truncated
// modes would take a period of the cut-off, stable at any contact stiffness. The relaxation,
// and the step load on a massless spring, lose energy: dissipated_energy() says how much.
#include "coupling/elastic_body.h"
#include "coupling/exchange_stability.h"

#include <limits>

namespace softimpact::coupling {

class ModalPlate final : public ElasticBody {
public:
  // omega [rad/s]; shape: per mode, its value on each node of `face` (mass-orthonormal modes,
  // kg^-1/2); flexibility: nodes x nodes, G(i, j) at [j * nodes + i] [m/N]; mass: the
  // structure's [kg] (reported, not used by the dynamics).
  ModalPlate(InterfaceMesh face, std::vector<double> omega, std::vector<std::vector<double>> shape,
             std::vector<double> flexibility, double mass);
  std::string name() const override { return "modal plate"; }
  const InterfaceMesh& interface() const override { return mesh_; }
  void advance(double dt, const std::vector<double>& nodal_force) override;
  // The velocity is the modes' alone: the quasi-static part has no mass, and its rate (that of
  // the grains' step-to-step load) in the contacts' dashpots spoils the ledger
  // (docs/coupling.md).
  void surface(std::vector<double>& w, std::vector<double>& w_dot) const override;
  double kinetic_energy() const override;
  double strain_energy() const override;
  double work_received() const override { return work_; }
  double dissipated_energy() const override { return dissipated_; }
  bool answers_within_a_step() const override { return has_flexibility_; }
  void take_face_contacts(const std::vector<FaceContact>& contacts) override;
  std::string exchange_note() const override;
  double exchange_number() const { return number_.value(); }
  double relaxation() const { return beta_; } // beta of the next step
  // Off: G answers the load itself at any exchange number (to study the failure). On, beta
  // is the least of onset / rho over the run so far.
  void relax_when_needed(bool on) { relax_ = on; }
  double stable_step() const override { return std::numeric_limits<double>::infinity(); }
  double mass() const override { return mass_; }
  std::size_t modes() const { return omega_.size(); }
  // The state its stresses come from (coupling/modal_damage.h): the modal coordinates, and the
  // load on each node that the residual flexibility answers (the relaxed one).
  const std::vector<double>& coordinates() const { return q_; }
  const std::vector<double>& relaxed_load() const { return load_; }
  double omega(std::size_t mode) const { return omega_[mode]; } // [rad/s]
  double shape(std::size_t mode, std::size_t node) const {
    return shape_[node * omega_.size() + mode];
  }
  double highest_frequency() const { return omega_.empty() ? 0.0 : omega_.back(); } // [rad/s]
  bool can_checkpoint() const override { return true; }
  void save_state(dem::StateWriter& w) const override;
  void restore_state(dem::StateReader& r) override;

private:
  double residual_energy() const; // the quasi-static part's, L~ . G L~ / 2

  InterfaceMesh mesh_;
  std::vector<double> omega_;
  std::vector<double> shape_; // node-major: shape_[i * modes + m], the modes of a node together
  std::vector<double> flexibility_;
  double mass_;
  std::vector<double> q_, q_dot_, modal_load_;
  std::vector<double> w_, w_dot_, quasi_static_, load_; // load_: the relaxed load G answers
  std::vector<double> previous_;
  std::vector<std::size_t> loaded_;
  double work_ = 0, dissipated_ = 0;
  bool has_flexibility_ = false, relax_ = true;
  ExchangeNumber number_;
  double beta_ = 1, most_rho_ = 0;
};

} // namespace softimpact::coupling
