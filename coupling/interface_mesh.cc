#include "coupling/interface_mesh.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace softimpact::coupling {

namespace {

void require_increasing(const std::vector<double>& v, const char* axis) {
  bool ok = v.size() >= 2;
  for (std::size_t i = 1; ok && i < v.size(); ++i)
    ok = std::isfinite(v[i - 1]) && std::isfinite(v[i]) && v[i] > v[i - 1];
  if (!ok)
    throw std::invalid_argument(std::string("interface mesh: the ") + axis +
                                " vertices must be at least two, finite and increasing");
}

// Node coordinate k of a row: vertices at even k, cell midpoints at odd k.
double node_coordinate(const std::vector<double>& v, std::size_t k) {
  return k % 2 == 0 ? v[k / 2] : 0.5 * (v[k / 2] + v[k / 2 + 1]);
}

// The cell of a coordinate (the last cell owns its right edge) and the 1D quadratic Lagrange
// values on its nodes at 0, 1/2 and 1 of the cell.
std::size_t quadratic_weights(const std::vector<double>& v, double x, double w[3]) {
  const auto it = std::upper_bound(v.begin(), v.end(), x);
  std::size_t c = it == v.begin() ? 0 : static_cast<std::size_t>(it - v.begin()) - 1;
  c = std::min(c, v.size() - 2);
  const double s = (x - v[c]) / (v[c + 1] - v[c]);
  w[0] = 2.0 * (s - 0.5) * (s - 1.0);
  w[1] = -4.0 * s * (s - 1.0);
  w[2] = 2.0 * s * (s - 0.5);
  return c;
}

} // namespace

InterfaceMesh::InterfaceMesh(std::vector<double> x_vertices, std::vector<double> y_vertices)
    : xv_(std::move(x_vertices)), yv_(std::move(y_vertices)) {
  require_increasing(xv_, "x");
  require_increasing(yv_, "y");
  nx_ = 2 * (xv_.size() - 1) + 1;
  ny_ = 2 * (yv_.size() - 1) + 1;
}

double InterfaceMesh::node_x(std::size_t k) const {
  return rigid() ? 0.0 : node_coordinate(xv_, k % nx_);
}

double InterfaceMesh::node_y(std::size_t k) const {
  return rigid() ? 0.0 : node_coordinate(yv_, k / nx_);
}

InterfaceMesh InterfaceMesh::rescaled(double x0, double y0, double s) const {
  if (rigid())
    return {};
  std::vector<double> x = xv_, y = yv_;
  for (double& a : x)
    a = (a - x0) * s;
  for (double& a : y)
    a = (a - y0) * s;
  return InterfaceMesh(std::move(x), std::move(y));
}

bool InterfaceMesh::contains(double x, double y) const {
  return rigid() || (x >= xv_.front() && x <= xv_.back() && y >= yv_.front() && y <= yv_.back());
}

InterfaceMesh::Stencil InterfaceMesh::stencil(double x, double y) const {
  Stencil s;
  if (rigid()) {
    s.node[0] = 0;
    s.weight[0] = 1.0;
    s.size = 1;
    return s;
  }
  if (!contains(x, y)) {
    std::ostringstream o;
    o << "the point (" << x << ", " << y << ") is off the target's face [" << xv_.front() << ", "
      << xv_.back() << "] x [" << yv_.front() << ", " << yv_.back() << "]";
    throw std::out_of_range(o.str());
  }
  double wx[3], wy[3];
  const std::size_t cx = quadratic_weights(xv_, x, wx), cy = quadratic_weights(yv_, y, wy);
  for (int b = 0; b < 3; ++b)
    for (int a = 0; a < 3; ++a) {
      s.node[s.size] = static_cast<std::uint32_t>((2 * cy + b) * nx_ + 2 * cx + a);
      s.weight[s.size] = wx[a] * wy[b];
      ++s.size;
    }
  return s;
}

void InterfaceMesh::spread(double x, double y, double f, std::vector<double>& nodal) const {
  const Stencil s = stencil(x, y);
  for (int k = 0; k < s.size; ++k)
    nodal[s.node[k]] += s.weight[k] * f;
}

double InterfaceMesh::interpolate(const std::vector<double>& nodal, double x, double y) const {
  const Stencil s = stencil(x, y);
  double v = 0;
  for (int k = 0; k < s.size; ++k)
    v += s.weight[k] * nodal[s.node[k]];
  return v;
}

std::vector<double> InterfaceMesh::nodal_areas() const {
  if (rigid())
    return {0.0}; // no face: an unbounded plane
  std::vector<double> a(size(), 0.0);
  // Simpson's weights: the integrals of the three quadratic shape functions over a cell.
  constexpr double w[3] = {1.0 / 6, 4.0 / 6, 1.0 / 6};
  for (std::size_t cy = 0; cy + 1 < yv_.size(); ++cy)
    for (std::size_t cx = 0; cx + 1 < xv_.size(); ++cx) {
      const double hx = xv_[cx + 1] - xv_[cx], hy = yv_[cy + 1] - yv_[cy];
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i)
          a[(2 * cy + j) * nx_ + 2 * cx + i] += w[i] * hx * w[j] * hy;
    }
  return a;
}

} // namespace softimpact::coupling
