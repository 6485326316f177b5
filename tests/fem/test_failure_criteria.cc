// The failure criteria (fem/failure_criteria.h) against hand-worked stress states: each
// strength alone is onset in its own mode, mixed states give the numbers the formulas give
// (worked here, not taken from the code), the load factor brings each index to 1, and a ply
// turned with its stress changes nothing.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "fem/failure_criteria.h"

using namespace softimpact::fem;

namespace {

const PlyStrengths im7; // IM7/8552, the defaults

PlyStress only(int component, double value) {
  PlyStress s{};
  s[component] = value;
  return s;
}

PlyStress times(const PlyStress& s, double factor) {
  PlyStress out = s;
  for (double& x : out)
    x *= factor;
  return out;
}

// A stress physically turned by phi about z, computed as Q sigma Q^T on 3 x 3 matrices.
PlyStress turned(const PlyStress& v, double phi_deg) {
  const double t = phi_deg * M_PI / 180;
  const double q[3][3] = {{std::cos(t), -std::sin(t), 0}, {std::sin(t), std::cos(t), 0}, {0, 0, 1}};
  const double s[3][3] = {{v[0], v[5], v[4]}, {v[5], v[1], v[3]}, {v[4], v[3], v[2]}};
  double r[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l)
          r[i][j] += q[i][k] * s[k][l] * q[j][l];
  return {{r[0][0], r[1][1], r[2][2], r[1][2], r[0][2], r[0][1]}};
}

constexpr double tight = 1e-12;

} // namespace

TEST(Criteria, EachStrengthAloneIsOnsetInItsOwnMode) {
  const struct {
    int component;
    double value;
    const char* name;
  } alone[] = {{0, im7.Xt, "Xt"}, {0, -im7.Xc, "Xc"},  {1, im7.Yt, "Yt"},   {1, -im7.Yc, "Yc"},
               {2, im7.Zt, "Zt"}, {3, im7.S23, "S23"}, {4, im7.S13, "S13"}, {5, im7.S12, "S12"}};
  for (const auto& a : alone) {
    SCOPED_TRACE(a.name);
    const PlyStress s = only(a.component, a.value);
    EXPECT_NEAR(max_stress(s, im7).index, 1, tight);
    EXPECT_NEAR(tsai_wu(s, im7).index, 1, tight);
    EXPECT_NEAR(tsai_wu(s, im7).load_factor, 1, tight);
  }
  // Hashin: each mode from its own strength, 0 in the modes whose sign condition fails or
  // whose terms are all zero.
  auto modes = [](const PlyStress& s) {
    const HashinModes m = hashin(s, im7);
    return std::array<double, 4>{{m.fibre_tension.index, m.fibre_compression.index,
                                  m.matrix_tension.index, m.matrix_compression.index}};
  };
  auto expect_modes = [&](const PlyStress& s, std::array<double, 4> expected) {
    const auto got = modes(s);
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(got[k], expected[k], tight) << "mode " << k;
  };
  expect_modes(only(0, im7.Xt), {{1, 0, 0, 0}});
  expect_modes(only(0, -im7.Xc), {{0, 1, 0, 0}});
  expect_modes(only(1, im7.Yt), {{0, 0, 1, 0}});
  expect_modes(only(2, im7.Yt), {{0, 0, 1, 0}}); // s22 + s33 enters the matrix modes
  expect_modes(only(1, -im7.Yc), {{0, 0, 0, 1}});
  expect_modes(only(3, im7.S23), {{0, 0, 1, 0}});
  // Axial shear enters fibre tension and the matrix modes alike, as Hashin wrote them.
  expect_modes(only(5, im7.S12), {{1, 0, 1, 0}});
  expect_modes(only(4, im7.S12), {{1, 0, 1, 0}});
  // Delamination: tension through the thickness and the two interlaminar shears; compression
  // closes the interface.
  EXPECT_NEAR(delamination(only(2, im7.Zt), im7).index, 1, tight);
  EXPECT_NEAR(delamination(only(4, im7.S13), im7).index, 1, tight);
  EXPECT_NEAR(delamination(only(3, im7.S23), im7).index, 1, tight);
  EXPECT_EQ(delamination(only(2, -im7.Yc), im7).index, 0);
  EXPECT_EQ(delamination(only(2, -im7.Yc), im7).load_factor, INFINITY);
}

TEST(Criteria, MixedStatesGiveWhatTheFormulasGive) {
  // Half the fibre strength with half the axial shear strength: (1/2)^2 + (1/2)^2 = 1/2 in
  // fibre tension, reached at sqrt(2) times the stress; the matrix tension sees the shear only.
  const PlyStress s = {{0.5 * im7.Xt, 0, 0, 0, 0, 0.5 * im7.S12}};
  const HashinModes m = hashin(s, im7);
  EXPECT_NEAR(m.fibre_tension.index, 0.5, tight);
  EXPECT_NEAR(m.fibre_tension.load_factor, std::sqrt(2.0), tight);
  EXPECT_NEAR(m.matrix_tension.index, 0.25, tight);
  EXPECT_NEAR(max_stress(s, im7).index, 0.5, tight);
  // Tsai-Wu at s11 = 1000, s22 = 30, t12 = 50 MPa, by hand: F1 = 1/Xt - 1/Xc, F2 = 1/Yt - 1/Yc,
  // F11 = 1/(Xt Xc), F22 = 1/(Yt Yc), F12 = -sqrt(F11 F22)/2, F66 = 1/S12^2; the factor solves
  // a l^2 + b l = 1.
  const double Xt = 2326.2, Xc = 1200.1, Yt = 62.3, Yc = 199.8, S12 = 92.3; // MPa
  const double s1 = 1000, s2 = 30, t = 50;
  const double F1 = 1 / Xt - 1 / Xc, F2 = 1 / Yt - 1 / Yc, F11 = 1 / (Xt * Xc), F22 = 1 / (Yt * Yc),
               F12 = -0.5 * std::sqrt(F11 * F22);
  const double b = F1 * s1 + F2 * s2;
  const double a = F11 * s1 * s1 + F22 * s2 * s2 + 2 * F12 * s1 * s2 + t * t / (S12 * S12);
  const double lambda = (-b + std::sqrt(b * b + 4 * a)) / (2 * a);
  const Onset tw = tsai_wu({{s1 * 1e6, s2 * 1e6, 0, 0, 0, t * 1e6}}, im7);
  EXPECT_NEAR(tw.load_factor, lambda, 1e-12 * lambda);
  EXPECT_NEAR(tw.index, 1 / lambda, 1e-12 / lambda);
  // Hashin's matrix compression at s22 = -100, s33 = -20, t23 = 10, t12 = 30 MPa, by hand.
  const double S23 = 75.3, tr = -120;
  const double mc = (std::pow(Yc / (2 * S23), 2) - 1) * tr / Yc + tr * tr / (4 * S23 * S23) +
                    (10.0 * 10 - (-100.0) * (-20)) / (S23 * S23) + 30.0 * 30 / (S12 * S12);
  const PlyStress c = {{0, -100e6, -20e6, 10e6, 0, 30e6}};
  EXPECT_NEAR(hashin(c, im7).matrix_compression.index, mc, 1e-12);
  // Every load factor brings its index to 1.
  for (const PlyStress& x : {s, c, PlyStress{{-800e6, 40e6, -30e6, 5e6, 20e6, -60e6}}}) {
    const HashinModes h = hashin(x, im7);
    for (Onset HashinModes::*mode :
         {&HashinModes::fibre_tension, &HashinModes::fibre_compression,
          &HashinModes::matrix_tension, &HashinModes::matrix_compression}) {
      const double factor = (h.*mode).load_factor;
      if (std::isfinite(factor)) {
        EXPECT_NEAR((hashin(times(x, factor), im7).*mode).index, 1, 1e-10);
      }
    }
    EXPECT_NEAR(tsai_wu(times(x, tsai_wu(x, im7).load_factor), im7).index, 1, 1e-10);
  }
}

TEST(Criteria, APlyTurnedWithItsStressChangesNothing) {
  // The stress in a ply's axes from the 3 x 3 rotation, then the same ply and stress both turned
  // by phi about z: the same ply stresses, so the same indices.
  const PlyStress laminate = {{300e6, -40e6, 10e6, 15e6, -25e6, 35e6}};
  for (double angle : {0.0, 45.0, -45.0, 90.0, 30.0}) {
    const PlyStress ply = to_ply_axes(laminate, angle);
    const PlyStress direct = turned(laminate, -angle); // the axes turned by angle
    for (int k = 0; k < 6; ++k)
      EXPECT_NEAR(ply[k], direct[k], 1e-6) << "angle " << angle << ", component " << k;
    for (double phi : {90.0, 17.0}) {
      const PlyStress again = to_ply_axes(turned(laminate, phi), angle + phi);
      for (int k = 0; k < 6; ++k)
        EXPECT_NEAR(again[k], ply[k], 1e-6) << "angle " << angle << ", turned by " << phi;
      EXPECT_NEAR(tsai_wu(again, im7).index, tsai_wu(ply, im7).index, 1e-12);
      EXPECT_NEAR(hashin(again, im7).matrix_tension.index, hashin(ply, im7).matrix_tension.index,
                  1e-12);
      EXPECT_NEAR(delamination(again, im7).index, delamination(ply, im7).index, 1e-12);
    }
  }
}

TEST(Criteria, IsotropicIndicesFromTheirYieldAndTensileStrengths) {
  const double yield = 503e6, tensile = 572e6; // aluminium 7075-T6
  EXPECT_NEAR(von_mises(only(0, yield), yield).index, 1, tight);
  EXPECT_NEAR(von_mises(only(5, yield / std::sqrt(3.0)), yield).index, 1, tight);
  EXPECT_NEAR(von_mises({{yield, yield, yield, 0, 0, 0}}, yield).index, 0, tight); // hydrostatic
  // Pure shear t12 = t: principal stresses +-t; turned, the largest is the same.
  const PlyStress shear = only(5, 100e6);
  EXPECT_NEAR(max_principal(shear, tensile).index, 100e6 / tensile, 1e-12);
  EXPECT_NEAR(max_principal(turned({{200e6, -50e6, 30e6, 10e6, 0, 40e6}}, 33), tensile).index,
              max_principal({{200e6, -50e6, 30e6, 10e6, 0, 40e6}}, tensile).index, 1e-12);
  EXPECT_NEAR(max_principal(only(2, -300e6), tensile).index, 0, tight); // compression only
}
