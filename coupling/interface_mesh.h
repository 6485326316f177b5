#pragma once
// The interface mesh of the exchange (preCICE's idea): the target's top face as the nodes of
// its own finite elements. Forces go from contact points to the nodes with the face's shape
// functions (conservative: the total force and its moment are kept exactly); the surface's
// height and velocity come back with the same functions (consistent: a field the elements
// represent is seen exactly). The plate's top face is a grid of rectangular Q2 faces
// (biquadratic Lagrange: nodes at the corners, edge midpoints and centres); a target that
// moves as one (a plane on a spring) is a single node of weight 1 everywhere.
#include <array>
#include <cstdint>
#include <vector>

namespace softimpact::coupling {

class InterfaceMesh {
public:
  // One node that carries every point with weight 1.
  InterfaceMesh() = default;
  // Cells between consecutive vertices of x and of y (each increasing, at least two).
  InterfaceMesh(std::vector<double> x_vertices, std::vector<double> y_vertices);

  std::size_t size() const { return rigid() ? 1 : nx_ * ny_; }
  bool rigid() const { return xv_.empty(); }
  double node_x(std::size_t k) const;
  double node_y(std::size_t k) const;
  // The same mesh with every coordinate multiplied by s and shifted by -(x0, y0) first.
  InterfaceMesh rescaled(double x0, double y0, double s) const;
  // Whether (x, y) lies on the face (edges included); a rigid face is unbounded.
  bool contains(double x, double y) const;

  // The nodes and shape-function values at (x, y): on a cell edge or vertex any touching cell
  // gives the same values of a continuous field.
  struct Stencil {
    std::array<std::uint32_t, 9> node{};
    std::array<double, 9> weight{};
    int size = 0;
  };
  Stencil stencil(double x, double y) const; // (x, y) must be on the face

  // Conservative: adds the point force f at (x, y) to the nodal forces.
  void spread(double x, double y, double f, std::vector<double>& nodal) const;
  // Consistent: the nodal field's value at (x, y).
  double interpolate(const std::vector<double>& nodal, double x, double y) const;
  // Each node's share of the face, the integral of its shape function: a uniform pressure p
  // maps to the nodal forces p a_i, so nodal forces f_i over a_i are a pressure.
  std::vector<double> nodal_areas() const;

private:
  std::vector<double> xv_, yv_;
  std::size_t nx_ = 0, ny_ = 0; // nodes per row and per column: 2 cells + 1
};

} // namespace softimpact::coupling
