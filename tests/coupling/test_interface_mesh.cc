// The interface mesh against what its shape functions must do whatever the code: partition of
// unity and linear reproduction (total force and moment of mapped point forces kept), and exact
// interpolation of a biquadratic field (docs/oracles.md, conservative mapping).
#include "coupling/interface_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using softimpact::coupling::InterfaceMesh;

namespace {

// A graded grid like the plate's clamped window (fine inside, one wide cell each side).
InterfaceMesh graded_mesh() {
  return InterfaceMesh({-0.075, -0.0625, -0.04, -0.02, 0.0, 0.015, 0.0625, 0.075},
                       {-0.05, -0.0375, -0.01, 0.0, 0.02, 0.0375, 0.05});
}

struct PointForce {
  double x, y, f;
};

// Random points, a third of them on element edges and vertices.
std::vector<PointForce> random_points(std::mt19937_64& rng, int n) {
  const std::vector<double> xv = {-0.075, -0.0625, -0.04, -0.02, 0.0, 0.015, 0.0625, 0.075};
  const std::vector<double> yv = {-0.05, -0.0375, -0.01, 0.0, 0.02, 0.0375, 0.05};
  std::uniform_real_distribution<double> ux(-0.075, 0.075), uy(-0.05, 0.05), uf(-10, 100);
  std::uniform_int_distribution<int> pick(0, 5), ix(0, 7), iy(0, 6);
  std::vector<PointForce> p;
  for (int k = 0; k < n; ++k) {
    double x = ux(rng), y = uy(rng);
    const int kind = pick(rng);
    if (kind == 0)
      x = xv[ix(rng)]; // on a vertical edge
    else if (kind == 1)
      y = yv[iy(rng)]; // on a horizontal edge
    else if (kind == 2) {
      x = xv[ix(rng)]; // on a vertex
      y = yv[iy(rng)];
    }
    p.push_back({x, y, uf(rng)});
  }
  return p;
}

} // namespace

TEST(InterfaceMesh, MappedForcesKeepTheTotalForceAndMoment) {
  const InterfaceMesh mesh = graded_mesh();
  std::mt19937_64 rng(11);
  const auto points = random_points(rng, 500);
  std::vector<double> nodal(mesh.size(), 0.0);
  double f = 0, mx = 0, my = 0, scale = 0;
  for (const PointForce& p : points) {
    mesh.spread(p.x, p.y, p.f, nodal);
    f += p.f;
    mx += p.y * p.f; // moment of a z force about the x and y axes through the origin
    my += -p.x * p.f;
    scale += std::abs(p.f);
  }
  double nf = 0, nmx = 0, nmy = 0;
  for (std::size_t k = 0; k < mesh.size(); ++k) {
    nf += nodal[k];
    nmx += mesh.node_y(k) * nodal[k];
    nmy += -mesh.node_x(k) * nodal[k];
  }
  EXPECT_NEAR(nf, f, 1e-13 * scale);
  EXPECT_NEAR(nmx, mx, 1e-13 * scale * 0.075);
  EXPECT_NEAR(nmy, my, 1e-13 * scale * 0.075);
}

TEST(InterfaceMesh, BiquadraticFieldIsInterpolatedExactly) {
  const InterfaceMesh mesh = graded_mesh();
  // A field of the elements' own space, and the top-face field a Q2 plate can carry.
  auto field = [](double x, double y) {
    return 0.3 - 2 * x + 5 * y + 40 * x * y - 70 * x * x + 90 * y * y + 800 * x * x * y -
           600 * x * y * y + 9000 * x * x * y * y;
  };
  std::vector<double> nodal(mesh.size());
  for (std::size_t k = 0; k < mesh.size(); ++k)
    nodal[k] = field(mesh.node_x(k), mesh.node_y(k));
  std::mt19937_64 rng(5);
  for (const PointForce& p : random_points(rng, 500))
    EXPECT_NEAR(mesh.interpolate(nodal, p.x, p.y), field(p.x, p.y), 1e-14)
        << "at " << p.x << ", " << p.y;
}

TEST(InterfaceMesh, NodalAreasAreTheShapeFunctionsIntegrals) {
  // Each node's area against the integral of its shape function, taken here by 3 x 3 Gauss
  // points per cell (exact for a biquadratic field) through the mesh's own interpolation; and
  // together they make the face's area, 0.15 x 0.1 m.
  const InterfaceMesh mesh = graded_mesh();
  const std::vector<double> xv = {-0.075, -0.0625, -0.04, -0.02, 0.0, 0.015, 0.0625, 0.075};
  const std::vector<double> yv = {-0.05, -0.0375, -0.01, 0.0, 0.02, 0.0375, 0.05};
  const double g[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, w[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  const std::vector<double> area = mesh.nodal_areas();
  ASSERT_EQ(area.size(), mesh.size());
  double total = 0;
  for (std::size_t node = 0; node < mesh.size(); ++node) {
    std::vector<double> unit(mesh.size(), 0.0);
    unit[node] = 1.0;
    double integral = 0;
    for (std::size_t cy = 0; cy + 1 < yv.size(); ++cy)
      for (std::size_t cx = 0; cx + 1 < xv.size(); ++cx) {
        const double hx = xv[cx + 1] - xv[cx], hy = yv[cy + 1] - yv[cy];
        for (int j = 0; j < 3; ++j)
          for (int i = 0; i < 3; ++i)
            integral +=
                w[i] * w[j] * hx * hy / 4 *
                mesh.interpolate(unit, xv[cx] + hx * (1 + g[i]) / 2, yv[cy] + hy * (1 + g[j]) / 2);
      }
    EXPECT_NEAR(area[node], integral, 1e-17) << "node " << node;
    total += area[node];
  }
  EXPECT_NEAR(total, 0.15 * 0.1, 1e-16);
}

TEST(InterfaceMesh, RigidFaceIsOneNodeOfWeightOne) {
  const InterfaceMesh mesh;
  EXPECT_EQ(mesh.size(), 1u);
  std::vector<double> nodal(1, 0.0);
  mesh.spread(12.0, -3.0, 2.5, nodal);
  EXPECT_EQ(nodal[0], 2.5);
  EXPECT_EQ(mesh.interpolate({7.0}, 100.0, 100.0), 7.0);
}

TEST(InterfaceMesh, RefusesPointsOffTheFaceAndBadVertices) {
  const InterfaceMesh mesh = graded_mesh();
  EXPECT_THROW(mesh.stencil(0.08, 0.0), std::out_of_range);
  EXPECT_THROW(InterfaceMesh({0.0, 0.0}, {0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(InterfaceMesh({0.0}, {0.0, 1.0}), std::invalid_argument);
}
