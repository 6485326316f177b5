#include "coupling/modal_plate.h"

#include "coupling/oscillator.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace softimpact::coupling {

ModalPlate::ModalPlate(InterfaceMesh face, std::vector<double> omega,
                       std::vector<std::vector<double>> shape, std::vector<double> flexibility,
                       double mass)
    : mesh_(std::move(face)), omega_(std::move(omega)), flexibility_(std::move(flexibility)),
      mass_(mass) {
  const std::size_t n = mesh_.size(), modes = omega_.size();
  if (shape.size() != modes || flexibility_.size() != n * n)
    throw std::invalid_argument("modal plate: one shape per mode and a nodes x nodes "
                                "flexibility are needed");
  shape_.resize(n * modes);
  for (std::size_t m = 0; m < modes; ++m) {
    if (!(omega_[m] > 0) || !std::isfinite(omega_[m]) || shape[m].size() != n)
      throw std::invalid_argument("modal plate: mode " + std::to_string(m) +
                                  " needs a finite frequency > 0 and a value on every node");
    for (std::size_t i = 0; i < n; ++i)
      shape_[i * modes + m] = shape[m][i];
  }
  q_.assign(omega_.size(), 0.0);
  q_dot_.assign(omega_.size(), 0.0);
  w_.assign(n, 0.0);
  w_dot_.assign(n, 0.0);
  quasi_static_.assign(n, 0.0);
  load_.assign(n, 0.0);
  has_flexibility_ =
      std::any_of(flexibility_.begin(), flexibility_.end(), [](double g) { return g != 0.0; });
}

void ModalPlate::advance(double dt, const std::vector<double>& f) {
  const std::size_t n = mesh_.size();
  if (f.size() != n)
    throw std::invalid_argument("modal plate: one force per node is needed");
  // The bag loads a patch of the face: work on its nodes only.
  loaded_.clear();
  for (std::size_t j = 0; j < n; ++j)
    if (f[j] != 0.0)
      loaded_.push_back(j);
  const std::size_t modes = omega_.size();
  modal_load_.assign(modes, 0.0);
  for (std::size_t j : loaded_) {
    const double* s = shape_.data() + j * modes; // no element to bind with no mode
    for (std::size_t m = 0; m < modes; ++m)
      modal_load_[m] += s[m] * f[j];
  }
  for (std::size_t m = 0; m < modes; ++m)
    oscillator_step(q_[m], q_dot_[m], omega_[m], modal_load_[m] / (omega_[m] * omega_[m]), dt);
  // G answers the relaxed load (the load itself unless the exchange needs it otherwise).
  const double residual_before = residual_energy();
  if (beta_ == 1.0)
    load_ = f;
  else
    for (std::size_t j = 0; j < n; ++j)
      load_[j] += beta_ * (f[j] - load_[j]);
  previous_.swap(quasi_static_);
  std::vector<double>& g = quasi_static_;
  g.assign(n, 0.0);
  for (std::size_t j = 0; j < n; ++j)
    if (load_[j] != 0.0) {
      const double* column = flexibility_.data() + j * n;
      for (std::size_t i = 0; i < n; ++i)
        g[i] += column[i] * load_[j];
    }
  double work = 0, residual_work = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double w = g[i], v = 0;
    const double* s = shape_.data() + i * modes;
    for (std::size_t m = 0; m < modes; ++m) {
      w += s[m] * q_[m];
      v += s[m] * q_dot_[m];
    }
    work += f[i] * (w - w_[i]);
    residual_work += f[i] * (g[i] - previous_[i]);
    w_[i] = w;
    w_dot_[i] = v;
  }
  work_ += work;
  dissipated_ += residual_work - (residual_energy() - residual_before);
}

double ModalPlate::residual_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < load_.size(); ++i)
    e += 0.5 * load_[i] * quasi_static_[i];
  return e;
}

void ModalPlate::take_face_contacts(const std::vector<FaceContact>& contacts) {
  const double rho = number_.update(mesh_, flexibility_, contacts);
  // beta only falls: a face whose relaxation came and went with each contact that opened and
  // closed would jump between its answers, and do work it does not have.
  if (relax_ && rho > relaxation_onset)
    beta_ = std::min(beta_, relaxation_onset / rho);
  most_rho_ = std::max(most_rho_, rho);
}

std::string ModalPlate::exchange_note() const {
  std::ostringstream o;
  o << std::setprecision(3) << "exchange number (coupling/exchange_stability.h) up to " << most_rho_
    << ", edge " << exchange_edge;
  if (beta_ < 1)
    o << ": the residual flexibility answered relaxed, by " << beta_
      << " of the load a step at the least";
  return o.str();
}

void ModalPlate::surface(std::vector<double>& w, std::vector<double>& w_dot) const {
  w = w_;
  w_dot = w_dot_;
}

double ModalPlate::kinetic_energy() const {
  double e = 0; // the modes are mass-orthonormal; the quasi-static part has no mass
  for (double v : q_dot_)
    e += 0.5 * v * v;
  return e;
}

double ModalPlate::strain_energy() const {
  double e = 0; // the quasi-static part is stiffness-orthogonal to the kept modes
  for (std::size_t m = 0; m < omega_.size(); ++m)
    e += 0.5 * omega_[m] * omega_[m] * q_[m] * q_[m];
  return e + residual_energy();
}

} // namespace softimpact::coupling
