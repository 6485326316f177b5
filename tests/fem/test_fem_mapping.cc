// Conservative mapping (docs/oracles.md): point forces to nodal loads keep total force and moment;
// fields the elements represent exactly are evaluated at arbitrary points without error.
// Run on 1 and on 2 ranks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fem/plate_model.h"
#include "fem/plate_solver.h"
#include "plate_test_util.h"

using namespace softimpact::fem;
using dealii::Utilities::MPI::this_mpi_process;

namespace {
PlateParameters coupon_like() {
  PlateParameters p = test::isotropic_square(0.15, 0.004, 6, SupportType::clamped);
  p.length_y = 0.10;
  p.cells_y = 4;
  p.layers_isotropic = 2;
  return p;
}

// Random points of this rank, plus points exactly on mesh faces, edges and vertices (the
// mesh lines are at multiples of a/6, b/4, h/2), which lie on rank boundaries too.
std::vector<Point3> awkward_points(const PlateParameters& p, unsigned int seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> ux(0, p.length_x), uy(0, p.length_y), uz(-p.thickness, 0);
  std::uniform_int_distribution<int> ix(0, p.cells_x), iy(0, p.cells_y), iz(0, 2);
  const double hx = p.length_x / p.cells_x, hy = p.length_y / p.cells_y, hz = p.thickness / 2;
  std::vector<Point3> pts;
  for (int k = 0; k < 20; ++k)
    pts.emplace_back(ux(gen), uy(gen), uz(gen)); // interior
  for (int k = 0; k < 10; ++k)
    pts.emplace_back(ux(gen), uy(gen), 0.0); // top face
  for (int k = 0; k < 10; ++k)
    pts.emplace_back(ix(gen) * hx, uy(gen), uz(gen)); // on faces
  // On the mid-thickness face: with 2 ranks p4est splits the coarse cells (x fastest, z
  // slowest) there, so these lie on the rank boundary.
  for (int k = 0; k < 10; ++k)
    pts.emplace_back(ux(gen), uy(gen), -hz);
  for (int k = 0; k < 10; ++k)
    pts.emplace_back(ix(gen) * hx, iy(gen) * hy, uz(gen)); // edges
  for (int k = 0; k < 10; ++k)
    pts.emplace_back(ix(gen) * hx, iy(gen) * hy, -iz(gen) * hz); // vertices
  return pts;
}

std::vector<Tensor1> random_forces(std::size_t n, unsigned int seed) {
  std::mt19937 gen(seed + 1000);
  std::uniform_real_distribution<double> u(-10, 10);
  std::vector<Tensor1> f(n);
  for (auto& v : f)
    for (unsigned int c = 0; c < 3; ++c)
      v[c] = u(gen);
  return f;
}
} // namespace

TEST(Mapping, PointForcesKeepTotalForceAndMoment) {
  const PlateParameters p = coupon_like();
  PlateSolver plate(p, MPI_COMM_WORLD);
  const unsigned int rank = this_mpi_process(MPI_COMM_WORLD);
  const auto pts = awkward_points(p, 7 + rank);
  const auto forces = random_forces(pts.size(), 7 + rank);
  const Point3 about(0.03, 0.07, -0.001);
  Tensor1 f_in, m_in;
  double scale = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    f_in += forces[i];
    m_in += dealii::cross_product_3d(pts[i] - about, forces[i]);
    scale += forces[i].norm();
  }
  f_in = dealii::Utilities::MPI::sum(f_in, MPI_COMM_WORLD);
  m_in = dealii::Utilities::MPI::sum(m_in, MPI_COMM_WORLD);
  scale = dealii::Utilities::MPI::sum(scale, MPI_COMM_WORLD);

  const Vector load = plate.assemble_point_forces(pts, forces);
  const Tensor1 f_out = plate.total_force(load), m_out = plate.total_moment(load, about);
  for (unsigned int c = 0; c < 3; ++c) {
    EXPECT_NEAR(f_out[c], f_in[c], 1e-12 * scale) << "force component " << c;
    EXPECT_NEAR(m_out[c], m_in[c], 1e-12 * scale * p.length_x) << "moment component " << c;
  }
}

TEST(Mapping, AllPointsOnOneRankGiveTheSameLoad) {
  // Rank 0 holds every force: the load must not depend on who passes the points.
  const PlateParameters p = coupon_like();
  PlateSolver plate(p, MPI_COMM_WORLD);
  const unsigned int rank = this_mpi_process(MPI_COMM_WORLD);
  std::vector<Point3> pts;
  std::vector<Tensor1> forces;
  if (rank == 0) {
    pts = awkward_points(p, 3);
    forces = random_forces(pts.size(), 3);
  }
  const Vector load = plate.assemble_point_forces(pts, forces);
  Tensor1 f_in;
  for (const auto& f : forces)
    f_in += f;
  f_in = dealii::Utilities::MPI::sum(f_in, MPI_COMM_WORLD);
  const Tensor1 f_out = plate.total_force(load);
  for (unsigned int c = 0; c < 3; ++c)
    EXPECT_NEAR(f_out[c], f_in[c], 1e-12 * 600);
}

TEST(Mapping, TriquadraticFieldIsEvaluatedExactly) {
  const PlateParameters p = coupon_like();
  PlateSolver plate(p, MPI_COMM_WORLD);
  // A field in the Q2 space of every cell: products of quadratics in x, y, z.
  const auto field = [](const Point3& x) {
    Tensor1 u;
    u[0] = 1e-3 * (1 + 3 * x[0] - 20 * x[0] * x[0]) * (1 + 5 * x[1] * x[1]);
    u[1] = 2e-4 * x[0] * x[1] * (1 + 100 * x[2]) + 1e-5;
    u[2] = -1e-3 * x[0] * (0.15 - x[0]) * x[1] * (0.1 - x[1]) * (1 + 2000 * x[2] * x[2]) * 100;
    return u;
  };
  plate.interpolate_displacement(field);
  const unsigned int rank = this_mpi_process(MPI_COMM_WORLD);
  const auto pts = awkward_points(p, 11 + rank);
  const auto u = plate.displacement_at(pts);
  ASSERT_EQ(u.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Tensor1 e = field(pts[i]);
    for (unsigned int c = 0; c < 3; ++c)
      EXPECT_NEAR(u[i][c], e[c], 1e-15) << pts[i];
  }
}

TEST(Mapping, PlateModelInterfaceCountsForcesOnceAndEvaluatesTheTopFace) {
  PlateParameters p = coupon_like();
  PlateModel model(p);
  const unsigned int rank = this_mpi_process(MPI_COMM_WORLD);
  std::vector<PlateModel::Vector> pts, forces;
  if (rank == 0) {
    // Mesh vertices shared by 4 cells; the second a hair above the face (contact overlap).
    pts = {{{0.075, 0.05, 0.0}}, {{0.05, 0.025, 2e-6}}};
    forces = {{{0.0, 0.0, -100.0}}, {{1.0, 2.0, -50.0}}};
  }
  model.set_point_forces(pts, forces);
  const Tensor1 total = model.solver().total_force(model.solver().point_load());
  EXPECT_NEAR(total[2], -150.0, 1e-10);
  EXPECT_NEAR(total[0], 1.0, 1e-12);
  const double dt = 0.5 * model.critical_time_step();
  for (int n = 0; n < 20; ++n)
    model.advance(dt);
  EXPECT_NE(model.method_used().find("explicit"), std::string::npos) << model.method_used();
  std::vector<PlateModel::Vector> u, v;
  model.evaluate_top_surface(pts, u, v);
  ASSERT_EQ(u.size(), pts.size());
  if (rank == 0) {
    EXPECT_LT(u[0][2], 0.0); // pushed down
  }
  EXPECT_GT(model.work_received(), 0.0);
  // A point off the plate is refused on every rank (the check is collective).
  std::vector<PlateModel::Vector> off, push;
  if (rank == 0) {
    off = {{{0.2, 0.05, 0.0}}};
    push = {{{0.0, 0.0, -1.0}}};
  }
  EXPECT_THROW(model.set_point_forces(off, push), std::runtime_error);
  // Work in = energy stored, to the time-discretisation error of the explicit scheme.
  const double e = model.kinetic_energy() + model.strain_energy();
  EXPECT_NEAR(e / model.work_received(), 1.0, 0.02);
}
