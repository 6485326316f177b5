// Static closed forms of docs/oracles.md: Kirchhoff plates and the thick-laminate (FSDT) table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fem/mesh_steps.h"
#include "fem/plate_model.h"
#include "fem/plate_solver.h"
#include "plate_test_util.h"

using namespace softimpact::fem;

namespace {
// Mid-plane centre deflection under the parameter file's static load (along -z, so w < 0).
double centre_deflection(const PlateParameters& p) {
  PlateSolver plate(p, MPI_COMM_WORLD);
  plate.set_load_pattern(plate.assemble_static_load());
  plate.set_pattern_scale(1.0);
  plate.solve_static();
  const auto w =
      plate.displacement_at({Point3(0.5 * p.length_x, 0.5 * p.length_y, -0.5 * p.thickness)});
  return -w[0][2];
}
} // namespace

// a/h = 50: thin enough for Kirchhoff (the shear correction is ~0.1 % for simple support).
TEST(StaticPlate, SimplySupportedUniformLoadMatchesKirchhoff) {
  PlateParameters p = test::isotropic_square(1.0, 0.02, 8, SupportType::simply_supported);
  p.static_load = StaticLoadType::uniform;
  p.load_magnitude = 1e3;
  const double expected = 0.0040624 * p.load_magnitude / test::flexural_rigidity(p);
  const double w = centre_deflection(p);
  std::printf("SS uniform a/h=50 8x8x1 Q2: w = %.6e, Kirchhoff %.6e, error %+.3f %%\n", w, expected,
              100 * (w / expected - 1));
  EXPECT_NEAR(w / expected, 1.0, 0.01);
}

// Mesh/Grading: the same closed form on cells 2.5 times as wide at the edges as at the centre.
TEST(StaticPlate, AGradedMeshMeetsKirchhoffToo) {
  PlateParameters p = test::isotropic_square(1.0, 0.02, 8, SupportType::simply_supported);
  p.grading = 2.5;
  p.static_load = StaticLoadType::uniform;
  p.load_magnitude = 1e3;
  const double expected = 0.0040624 * p.load_magnitude / test::flexural_rigidity(p);
  const double w = centre_deflection(p);
  std::printf("SS uniform a/h=50 8x8x1 Q2 graded 2.5: w = %.6e, Kirchhoff %.6e, error %+.3f %%\n",
              w, expected, 100 * (w / expected - 1));
  EXPECT_NEAR(w / expected, 1.0, 0.01);
}

// Clamped: the fully fixed side face and the steeper curvature need a finer in-plane mesh;
// a/h = 50 keeps the FSDT shear correction (+0.7 %) inside the 1 % band.
TEST(StaticPlate, ClampedUniformLoadMatchesKirchhoff) {
  PlateParameters p = test::isotropic_square(1.0, 0.02, 24, SupportType::clamped);
  p.static_load = StaticLoadType::uniform;
  p.load_magnitude = 1e3;
  const double expected = 0.001265 * p.load_magnitude / test::flexural_rigidity(p);
  const double w = centre_deflection(p);
  std::printf("clamped uniform a/h=50 24x24x1 Q2: w = %.6e, Kirchhoff %.6e, error %+.3f %%\n", w,
              expected, 100 * (w / expected - 1));
  EXPECT_NEAR(w / expected, 1.0, 0.01);
}

// Table of docs/oracles.md (FSDT, Navier, sinusoidal load): the 3D solid sits above FSDT at small
// a/h (Pagano) and meets it in the thin limit.
TEST(StaticPlate, ThickCrossPlyLaminatesFollowTheFsdtTable) {
  struct Row {
    double a_over_h, fsdt_090_0, fsdt_0_90_90_0;
  };
  const Row table[] = {
      {4, 1.7758, 1.7095}, {10, 0.6693, 0.6627}, {20, 0.4921, 0.4912}, {100, 0.4337, 0.4337}};
  for (const char* layup : {"[0/90/0]", "[0/90]_s"}) {
    const bool three = std::string(layup) == "[0/90/0]";
    double previous = 1e30;
    for (const Row& r : table) {
      PlateParameters p = test::pagano_laminate(r.a_over_h, layup, 8);
      p.static_load = StaticLoadType::sinusoidal;
      p.load_magnitude = 1.0;
      const double w = centre_deflection(p);
      const double wbar = 100 * p.E22 * std::pow(p.thickness, 3) * w / (p.load_magnitude * 1.0);
      const double fsdt = three ? r.fsdt_090_0 : r.fsdt_0_90_90_0;
      std::printf("%s a/h=%5.0f 8x8 Q2, 1 layer/ply group: wbar = %.4f, FSDT %.4f (%+.2f %%)\n",
                  layup, r.a_over_h, wbar, fsdt, 100 * (wbar / fsdt - 1));
      EXPECT_LT(wbar, previous) << "w-bar must fall as the plate gets thinner";
      previous = wbar;
      if (r.a_over_h >= 100)
        EXPECT_NEAR(wbar / fsdt, 1.0, 0.02);
      else
        EXPECT_GT(wbar, 0.99 * fsdt) << "3D sits above FSDT at small a/h";
    }
  }
}

// Plies integrated inside the elements (Mesh/Element layers): one Q2 layer for the whole
// laminate still meets the thin limit of the table.
TEST(StaticPlate, PlyByPlyIntegratedLayerMeetsTheThinLimit) {
  for (const char* layup : {"[0/90/0]", "[0/90]_s"}) {
    PlateParameters p = test::pagano_laminate(100, layup, 8);
    p.element_layers = 1;
    p.static_load = StaticLoadType::sinusoidal;
    p.load_magnitude = 1.0;
    const double wbar = 100 * p.E22 * std::pow(p.thickness, 3) * centre_deflection(p);
    std::printf("%s a/h=100 8x8, 1 element layer integrated ply by ply: wbar = %.4f, FSDT 0.4337 "
                "(%+.2f %%)\n",
                layup, wbar, 100 * (wbar / 0.4337 - 1));
    EXPECT_NEAR(wbar / 0.4337, 1.0, 0.02);
  }
}

// Ply rotation inside the solver: a [0]_2 plate a x b and a [90]_2 plate b x a are mirror
// images (x <-> y), so their centre deflections agree to round-off.
TEST(StaticPlate, NinetyDegreePlyIsTheMirrorImageOfZero) {
  double w[2];
  for (int k = 0; k < 2; ++k) {
    PlateParameters p = test::pagano_laminate(50, k == 0 ? "[0]_2" : "[90]_2", 8);
    p.length_x = k == 0 ? 1.0 : 0.5;
    p.length_y = k == 0 ? 0.5 : 1.0;
    p.thickness = 0.02;
    p.cells_x = k == 0 ? 8 : 4;
    p.cells_y = k == 0 ? 4 : 8;
    p.static_load = StaticLoadType::uniform;
    w[k] = centre_deflection(p);
  }
  EXPECT_GT(w[0], 0.0);
  EXPECT_NEAR(w[1] / w[0], 1.0, 1e-9);
}

// The resource check counts the plate's unknowns before building it (apps/resources.h): the
// count must be the built mesh's, for every way the parameters shape the mesh.
TEST(PlateMesh, UnknownsCountedFromTheParametersAreTheBuiltMeshs) {
  std::vector<PlateParameters> cases(5);
  cases[0].support = SupportType::clamped_window; // the default coupon: rims around the window
  cases[1].support = SupportType::clamped;
  cases[2].element_layers = 0; // layers per ply group
  cases[2].layup = "[0/90]_s";
  cases[2].layers_per_group = 2;
  cases[3].material = MaterialType::isotropic;
  cases[3].layers_isotropic = 3;
  cases[4].cells_x = 5;
  cases[4].cells_y = 3;
  cases[4].window_x = 0.05;
  cases.push_back(cases[0]);
  cases.back().grading = 3; // wider outer window cells: fewer, wider rim cells
  for (const PlateParameters& p : cases) {
    PlateModel m(p);
    EXPECT_EQ(degrees_of_freedom(p), m.degrees_of_freedom());
  }
}

// graded_steps: n widths that fill the span, mirror-symmetric, growing from the middle by one
// ratio per cell so that the outermost over the innermost is the grading; a grading of 1 is
// the uniform mesh to the bit.
TEST(PlateMesh, GradedStepsFillTheSpanSymmetricallyWithTheAskedRatio) {
  for (unsigned int n : {3u, 4u, 5u, 12u, 13u})
    for (double g : {1.0, 1.7, 3.0}) {
      const std::vector<double> w = graded_steps(0.125, n, g);
      ASSERT_EQ(w.size(), n);
      double sum = 0;
      for (double x : w)
        sum += x;
      EXPECT_NEAR(sum, 0.125, 1e-15) << n << " " << g;
      for (unsigned int i = 0; i < n; ++i)
        EXPECT_NEAR(w[i], w[n - 1 - i], 1e-15) << n << " " << g;
      const double inner = w[n / 2], outer = w[0];
      EXPECT_NEAR(outer / inner, g, 1e-12) << n;
      for (unsigned int i = 0; i + 1 < n / 2; ++i) {
        EXPECT_GE(w[i], w[i + 1]) << n << " " << g;
      }
      if (g == 1.0) {
        for (double x : w)
          EXPECT_EQ(x, 0.125 / n);
      }
    }
}

// Pagano's exact 3D solution (J Compos Mater 4 (1970) 20), simply supported square [0/90/0]
// under q0 sin(pi x/a) sin(pi y/a) on the top face, the material of pagano_laminate: the
// deflection, the displacement-based in-plane stresses and the transverse shears recovered
// through the thickness (recovered_stress_at, docs/damage.md) within 3 % at S = a/h = 10 and
// 2 % at S = 20, on 16 x 16 cells with 2 element layers per ply. Normalised:
// w = 100 E_T h^3 w / (q0 a^4) at the mid-plane centre; sx = sx / (q0 S^2) at the centre on
// the faces, sy at the centre at +-h/6 (inside the middle ply), txy (over q0 S^2 too, an
// in-plane stress) at the corner on the faces, txz and tyz over q0 S;
// signs are those of the loaded face in compression (Pagano's table gives magnitudes with the
// loaded face first).
TEST(StaticPlate, PaganoCrossPlyDeflectionAndInPlaneStresses) {
  struct Row {
    double S, w, sx_top, sx_bottom, sy_upper, sy_lower, txz, tyz, txy;
    double tolerance;
  };
  const Row rows[] = {{10, 0.7530, 0.5906, -0.5898, 0.2845, -0.2882, 0.3573, 0.1228, 0.0289, 0.03},
                      {20, 0.5164, 0.5524, -0.5525, 0.2092, -0.2101, 0.3846, 0.0938, 0.0234, 0.02}};
  for (const Row& r : rows) {
    PlateParameters p = test::pagano_laminate(r.S, "[0/90/0]", 16);
    p.layers_per_group = 2;
    p.static_load = StaticLoadType::sinusoidal;
    p.load_magnitude = 1.0;
    PlateSolver plate(p, MPI_COMM_WORLD);
    plate.set_load_pattern(plate.assemble_static_load());
    plate.set_pattern_scale(1.0);
    plate.solve_static();
    const double a = 1, h = p.thickness, q0 = 1, nudge = 1e-9 * h;
    const double w = -plate.displacement_at({Point3(a / 2, a / 2, -h / 2)})[0][2];
    const auto s = plate.stress_at({Point3(a / 2, a / 2, -nudge), Point3(a / 2, a / 2, -h + nudge),
                                    Point3(a / 2, a / 2, -h / 3 - nudge),
                                    Point3(a / 2, a / 2, -2 * h / 3 + nudge), Point3(0, 0, -nudge),
                                    Point3(0, 0, -h + nudge), Point3(0, a / 2, -h / 2),
                                    Point3(a / 2, 0, -h / 2)});
    const double in_plane = q0 * r.S * r.S, shear = q0 * r.S;
    const double got[] = {100 * p.E22 * h * h * h * w / (q0 * a * a * a * a),
                          -s[0][0][0] / in_plane,
                          -s[1][0][0] / in_plane,
                          -s[2][1][1] / in_plane,
                          -s[3][1][1] / in_plane,
                          std::abs(s[4][0][1]) / in_plane,
                          std::abs(s[5][0][1]) / in_plane};
    const double expected[] = {r.w, r.sx_top, r.sx_bottom, r.sy_upper, r.sy_lower, r.txy, r.txy};
    const char* names[] = {"w",       "sx top",  "sx bottom", "sy +h/6",
                           "sy -h/6", "txy top", "txy bottom"};
    for (int k = 0; k < 7; ++k) {
      std::printf("Pagano S=%2.0f 16x16, 2 layers/ply: %-10s %.4f, exact %.4f (%+.2f %%)\n", r.S,
                  names[k], got[k], expected[k], 100 * (got[k] / expected[k] - 1));
      EXPECT_NEAR(got[k] / expected[k], 1, r.tolerance) << names[k] << " at S = " << r.S;
    }
    // The transverse stresses, recovered through the thickness; at the top face the applied
    // load (szz = -q0 at the centre, no shear), which the recovery does not impose.
    const auto t =
        plate.recovered_stress_at({{{0, a / 2}}, {{a / 2, 0}}, {{a / 2, a / 2}}}, {-h / 2, 0});
    const double recovered[] = {std::abs(t[0][0][0][2]) / shear, std::abs(t[1][0][1][2]) / shear};
    const double exact_shear[] = {r.txz, r.tyz};
    const double from_displacement[] = {std::abs(s[6][0][2]) / shear, std::abs(s[7][1][2]) / shear};
    const char* shear_names[] = {"txz", "tyz"};
    for (int k = 0; k < 2; ++k) {
      std::printf("Pagano S=%2.0f 16x16, 2 layers/ply: %-10s %.4f, exact %.4f (%+.2f %%); "
                  "displacement-based %.4f (%+.1f %%)\n",
                  r.S, shear_names[k], recovered[k], exact_shear[k],
                  100 * (recovered[k] / exact_shear[k] - 1), from_displacement[k],
                  100 * (from_displacement[k] / exact_shear[k] - 1));
      EXPECT_NEAR(recovered[k] / exact_shear[k], 1, r.tolerance) << shear_names[k];
    }
    std::printf("Pagano S=%2.0f recovered at the top face: szz %.4f (-1), txz %.1e, tyz %.1e\n",
                r.S, t[2][1][2][2] / q0, t[0][1][0][2] / shear, t[1][1][1][2] / shear);
    EXPECT_NEAR(t[2][1][2][2] / q0, -1, 0.01);
    EXPECT_LT(std::abs(t[0][1][0][2]) / shear, 1e-3 * r.txz);
    EXPECT_LT(std::abs(t[1][1][1][2]) / shear, 1e-3 * r.tyz);
  }
}
