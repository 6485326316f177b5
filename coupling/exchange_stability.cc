#include "coupling/exchange_stability.h"

#include <cmath>

namespace softimpact::coupling {

namespace {
void mark(const InterfaceMesh::Stencil& s, std::vector<char>& is_touched,
          std::vector<std::uint32_t>& touched) {
  for (int a = 0; a < s.size; ++a)
    if (!is_touched[s.node[a]]) {
      is_touched[s.node[a]] = 1;
      touched.push_back(s.node[a]);
    }
}
} // namespace

double ExchangeNumber::update(const InterfaceMesh& mesh, const std::vector<double>& flexibility,
                              const std::vector<FaceContact>& contacts, int iterations) {
  const std::size_t n = mesh.size();
  x_.resize(n, 0.0);
  g_.assign(n, 0.0);
  y_.assign(n, 0.0);
  is_touched_.assign(n, 0);
  touched_.clear();
  stencils_.clear();
  for (const FaceContact& c : contacts) {
    stencils_.push_back(mesh.stencil(c.x, c.y));
    mark(stencils_.back(), is_touched_, touched_);
  }
  rho_ = 0;
  if (touched_.empty())
    return rho_;
  // Off the touched nodes K G x vanishes: the vector lives on them. A node newly touched
  // starts at the others' mean size, so that a contact set that grows is seen at once.
  double norm = 0;
  for (std::uint32_t a : touched_)
    norm += x_[a] * x_[a];
  const double fresh = norm > 0 ? std::sqrt(norm / touched_.size()) : 1.0;
  for (std::size_t a = 0; a < n; ++a)
    x_[a] = is_touched_[a] ? (x_[a] != 0 ? x_[a] : fresh) : 0.0;
  for (int it = 0; it < iterations; ++it) {
    for (std::uint32_t a : touched_) {
      double sum = 0;
      for (std::uint32_t b : touched_)
        sum += flexibility[b * n + a] * x_[b];
      g_[a] = sum;
    }
    for (std::uint32_t a : touched_)
      y_[a] = 0.0;
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      const InterfaceMesh::Stencil& s = stencils_[c];
      double at = 0; // N_c . G x: the face's answer at the contact
      for (int a = 0; a < s.size; ++a)
        at += s.weight[a] * g_[s.node[a]];
      for (int a = 0; a < s.size; ++a)
        y_[s.node[a]] += contacts[c].stiffness * s.weight[a] * at;
    }
    double xx = 0, yy = 0;
    for (std::uint32_t a : touched_) {
      xx += x_[a] * x_[a];
      yy += y_[a] * y_[a];
    }
    if (!(yy > 0) || !(xx > 0))
      return rho_ = 0;
    rho_ = std::sqrt(yy / xx);
    const double scale = 1.0 / std::sqrt(yy);
    for (std::uint32_t a : touched_)
      x_[a] = y_[a] * scale;
  }
  return rho_;
}

void ExchangeNumber::save_state(dem::StateWriter& w) const {
  w.put(x_);
  w.put(rho_);
}

void ExchangeNumber::restore_state(dem::StateReader& r) {
  r.get(x_);
  r.get(rho_);
}

} // namespace softimpact::coupling
