// Natural frequencies of simply supported plates (docs/oracles.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "fem/plate_solver.h"
#include "plate_test_util.h"

using namespace softimpact::fem;

TEST(Modes, SimplySupportedIsotropicSquareMatchesOmegaMn) {
  const PlateParameters p = test::isotropic_square(1.0, 0.02, 12, SupportType::simply_supported);
  PlateSolver plate(p, MPI_COMM_WORLD);
  const auto hz = plate.compute_modes(3);
  const double D = test::flexural_rigidity(p), rho_h = p.density_isotropic * p.thickness;
  const int mn[3][2] = {{1, 1}, {1, 2}, {2, 1}};
  for (int k = 0; k < 3; ++k) {
    const double a = p.length_x;
    const double omega = M_PI * M_PI * (std::pow(mn[k][0] / a, 2) + std::pow(mn[k][1] / a, 2)) *
                         std::sqrt(D / rho_h);
    const double f = omega / (2 * M_PI);
    std::printf("isotropic a/h=50 12x12x1: mode %d %.3f Hz, Kirchhoff (%d,%d) %.3f Hz (%+.3f %%)\n",
                k + 1, hz[k], mn[k][0], mn[k][1], f, 100 * (hz[k] / f - 1));
    EXPECT_NEAR(hz[k] / f, 1.0, 0.01);
  }
}

// [0/90]_s is specially orthotropic (B = 0, D16 = D26 = 0): D_ij from classical lamination.
// Run with one element layer per ply group and with one layer integrated ply by ply.
class CrossPly : public ::testing::TestWithParam<unsigned int> {};

TEST_P(CrossPly, MatchesTheOrthotropicFormula) {
  PlateParameters p; // IM7/8552 ply
  p.element_layers = GetParam();
  p.material = MaterialType::orthotropic;
  p.layup = "[0/90]_s";
  p.length_x = 0.2;
  p.length_y = 0.1;
  p.thickness = 0.002; // a/h = 100 along x, 50 along y
  p.cells_x = 12;
  p.cells_y = 8;
  p.support = SupportType::simply_supported;
  PlateSolver plate(p, MPI_COMM_WORLD);
  const auto hz = plate.compute_modes(3);

  // Plane-stress reduced stiffness of the ply, rotated by 0 or 90 degrees.
  const double nu21 = p.nu12 * p.E22 / p.E11, den = 1 - p.nu12 * nu21;
  const double Q11 = p.E11 / den, Q22 = p.E22 / den, Q12 = p.nu12 * p.E22 / den, Q66 = p.G12;
  const double h = p.thickness, t = h / 4;
  // Outer plies (0 deg) at |z| in [t, 2t], inner (90 deg) at |z| in [0, t].
  const double outer = 2 * (std::pow(2 * t, 3) - std::pow(t, 3)) / 3,
               inner = 2 * std::pow(t, 3) / 3;
  const double D11 = Q11 * outer + Q22 * inner, D22 = Q22 * outer + Q11 * inner;
  const double D12 = Q12 * (outer + inner), D66 = Q66 * (outer + inner);
  const double rho_h = p.density_ply * h;
  std::vector<double> expected;
  for (int m = 1; m <= 4; ++m)
    for (int n = 1; n <= 4; ++n) {
      const double al = m * M_PI / p.length_x, be = n * M_PI / p.length_y;
      expected.push_back(
          std::sqrt((D11 * std::pow(al, 4) + 2 * (D12 + 2 * D66) * al * al * be * be +
                     D22 * std::pow(be, 4)) /
                    rho_h) /
          (2 * M_PI));
    }
  std::sort(expected.begin(), expected.end());
  for (int k = 0; k < 3; ++k) {
    std::printf("[0/90]_s 0.2x0.1x0.002 12x8, %s: mode %d %.2f Hz, CLT %.2f Hz (%+.3f %%)\n",
                GetParam() ? "1 element layer ply by ply" : "1 layer/group", k + 1, hz[k],
                expected[k], 100 * (hz[k] / expected[k] - 1));
    EXPECT_NEAR(hz[k] / expected[k], 1.0, 0.02);
  }
}
INSTANTIATE_TEST_SUITE_P(Modes, CrossPly, ::testing::Values(0u, 1u));
