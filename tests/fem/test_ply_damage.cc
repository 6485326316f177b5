// Failure indices of a plate (fem/ply_damage.h): where they are read, what a map holds, and the
// first-ply failure of a thin cross-ply plate against classical laminate theory.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fem/plate_model.h"
#include "fem/plate_solver.h"
#include "fem/ply_damage.h"

namespace softimpact::fem {
namespace {

std::size_t mode_at(const DamageMap& m, DamageMode mode) {
  for (std::size_t k = 0; k < m.modes.size(); ++k)
    if (m.modes[k] == mode)
      return k;
  ADD_FAILURE() << "no mode " << mode_name(mode);
  return 0;
}

TEST(PlyDamage, EveryPlyIsReadAtItsFacesAndMiddleAndEveryInterfaceOnce) {
  PlateParameters p;
  p.layup = "[0/90]_s"; // four plies, three interfaces
  p.thickness = 0.004;
  const auto d = damage_depths(p);
  ASSERT_EQ(d.size(), 4u * 3 + 3);
  unsigned int interfaces = 0;
  for (const DamageDepth& at : d) {
    const double t = p.thickness / 4, top = -t * at.layer;
    if (at.interface) {
      ++interfaces;
      EXPECT_NEAR(at.z, top - t, 1e-15);
    } else {
      EXPECT_LT(at.z, top);
      EXPECT_GT(at.z, top - t);
    }
  }
  EXPECT_EQ(interfaces, 3u);
  EXPECT_EQ(damage_modes(p).size(), 7u);
  p.layup = "[0]_4"; // one ply group but four plies: interfaces still
  EXPECT_EQ(damage_modes(p).size(), 7u);
  p.layup = "[0]";
  EXPECT_EQ(damage_modes(p).size(), 6u); // a single ply has no interface
  p.material = MaterialType::isotropic;
  EXPECT_EQ(damage_modes(p).size(), 2u);
  EXPECT_EQ(damage_depths(p).size(), 3u);
}

// A stress of Yt across the fibres of the 0 degree plies (sigma_yy) is matrix-tension onset in
// them and fibre tension far below onset in the 90 degree plies; the hotspot names a 0 ply;
// an envelope keeps the larger of two maps.
TEST(PlyDamage, AStateGivenPlyByPlyIsJudgedInEachPlysAxes) {
  PlateParameters p;
  p.layup = "[0/90]_s";
  const auto depths = damage_depths(p);
  const std::vector<std::array<double, 2>> columns = {{{0.01, 0.02}}, {{0.03, 0.04}}};
  std::vector<std::vector<PlyStress>> s(2, std::vector<PlyStress>(depths.size()));
  for (std::size_t d = 0; d < depths.size(); ++d)
    s[1][d] = {{0, p.strengths.Yt, 0, 0, 0, 0}}; // column 0 unloaded
  const DamageMap m = damage_map(p, columns, s);
  const std::size_t mt = mode_at(m, DamageMode::matrix_tension),
                    ft = mode_at(m, DamageMode::fibre_tension);
  const unsigned int plies = m.layers[mt];
  ASSERT_EQ(plies, 4u);
  for (unsigned int ply = 0; ply < plies; ++ply) {
    const bool zero_ply = ply == 0 || ply == 3;
    EXPECT_NEAR(m.index[mt][1 * plies + ply], zero_ply ? 1.0 : 0.0, 1e-12) << ply;
    const double fibre = std::pow(p.strengths.Yt / p.strengths.Xt, 2);
    EXPECT_NEAR(m.index[ft][1 * plies + ply], zero_ply ? 0.0 : fibre, 1e-12) << ply;
    EXPECT_EQ(m.index[mt][ply], 0.0); // column 0
  }
  EXPECT_NEAR(m.worst[mt].load_factor, 1.0, 1e-12);
  EXPECT_TRUE(m.worst[mt].layer == 0 || m.worst[mt].layer == 3);
  EXPECT_EQ(m.worst[mt].x, 0.03);
  const std::size_t delamination = mode_at(m, DamageMode::delamination);
  EXPECT_EQ(m.layers[delamination], 3u);
  EXPECT_EQ(m.worst[delamination].index, 0.0); // no interlaminar stress

  DamageMap envelope;
  keep_larger(envelope, m);
  for (auto& column : s)
    for (auto& at : column)
      at = {{0, 0.5 * p.strengths.Yt, 0, 0, 0, 0}};
  keep_larger(envelope, damage_map(p, columns, s));
  EXPECT_NEAR(envelope.index[mt][1 * plies], 1.0, 1e-12); // the earlier, larger one
  EXPECT_NEAR(envelope.index[mt][0], 0.25, 1e-12);        // the later one where it is larger
  EXPECT_NEAR(envelope.worst[mt].load_factor, 1.0, 1e-12);
  s.pop_back();
  EXPECT_THROW(damage_map(p, columns, s), std::invalid_argument);
}

// Classical laminate theory for a simply supported symmetric cross-ply plate under uniform
// pressure q (Navier's double sine series; Reddy, Mechanics of Laminated Composite Plates and
// Shells, 2004, section 5.2), written here from the theory: the plane stresses of each ply at
// depth zeta below the mid-plane (zeta < 0 above it), in the laminate's axes.
struct CrossPlyNavier {
  double a, b, h, q;
  double D11, D22, D12, D66;
  double Q11, Q22, Q12, Q66; // the 0 degree ply's reduced stiffness

  CrossPlyNavier(const PlateParameters& p, const std::vector<double>& angles, double pressure)
      : a(p.length_x), b(p.length_y), h(p.thickness), q(pressure) {
    const double nu21 = p.nu12 * p.E22 / p.E11, d = 1 - p.nu12 * nu21;
    Q11 = p.E11 / d;
    Q22 = p.E22 / d;
    Q12 = p.nu12 * p.E22 / d;
    Q66 = p.G12;
    D11 = D22 = D12 = D66 = 0;
    const double t = h / angles.size();
    for (std::size_t k = 0; k < angles.size(); ++k) {
      const double top = -h / 2 + k * t, bottom = top + t; // zeta, downwards
      const double i = (std::pow(bottom, 3) - std::pow(top, 3)) / 3;
      const bool zero = angles[k] == 0;
      D11 += (zero ? Q11 : Q22) * i;
      D22 += (zero ? Q22 : Q11) * i;
      D12 += Q12 * i;
      D66 += Q66 * i;
    }
  }

  // The deflection's (downwards) second derivatives w,xx, w,yy, w,xy at (x, y).
  std::array<double, 3> curvature(double x, double y) const {
    double wxx = 0, wyy = 0, wxy = 0;
    for (int m = 1; m < 400; m += 2)
      for (int n = 1; n < 400; n += 2) {
        const double al = m * M_PI / a, be = n * M_PI / b;
        const double d =
            D11 * std::pow(al, 4) + 2 * (D12 + 2 * D66) * al * al * be * be + D22 * std::pow(be, 4);
        const double w = 16 * q / (M_PI * M_PI * m * n * d);
        const double ss = std::sin(al * x) * std::sin(be * y);
        wxx -= w * al * al * ss;
        wyy -= w * be * be * ss;
        wxy += w * al * be * std::cos(al * x) * std::cos(be * y);
      }
    return {{wxx, wyy, wxy}};
  }

  // sigma_xx, sigma_yy, tau_xy of a ply of angle 0 or 90 at depth zeta, from the curvature:
  // Kirchhoff's strains zeta * curvature, the face under the load (zeta = -h/2) shortened.
  std::array<double, 3> stress(const std::array<double, 3>& w, double zeta, double angle) const {
    const double ex = -zeta * w[0], ey = -zeta * w[1], gxy = -2 * zeta * w[2];
    const bool zero = angle == 0;
    const double c11 = zero ? Q11 : Q22, c22 = zero ? Q22 : Q11;
    return {{c11 * ex + Q12 * ey, Q12 * ex + c22 * ey, Q66 * gxy}};
  }
};

// First-ply failure of a thin (a/h = 100) simply supported square [0/90]_s of IM7/8552 under
// uniform pressure, over a 17 x 17 grid of columns: the first ply to fail, its mode and place
// from the 3D plate (16 x 16 cells, one element layer per ply group) those of classical
// laminate theory, its load factor within 3 %; and within 3 % too the fibre and the matrix
// onsets of Hashin's criterion, Tsai-Wu's and maximum stress's. (Delamination is left out: the
// plane theory has no interlaminar stress.)
TEST(PlyDamage, FirstPlyFailureOfAThinCrossPlyMatchesClassicalLaminateTheory) {
  PlateParameters p;
  p.layup = "[0/90]_s";
  p.length_x = p.length_y = 0.2;
  p.thickness = 0.002;
  p.cells_x = p.cells_y = 16;
  p.element_layers = 0;
  p.layers_per_group = 1;
  p.support = SupportType::simply_supported;
  p.static_load = StaticLoadType::uniform;
  p.load_magnitude = 1.0; // Pa: the load factors are then the onset pressures
  PlateModel plate(p);
  auto& solver = plate.solver();
  solver.set_load_pattern(solver.assemble_static_load());
  solver.set_pattern_scale(1.0);
  solver.solve_static();
  std::vector<std::array<double, 2>> columns;
  for (int j = 0; j <= 16; ++j)
    for (int i = 0; i <= 16; ++i)
      columns.push_back({{p.length_x * i / 16, p.length_y * j / 16}});
  const DamageMap fe = plate.damage_at(columns);

  const std::vector<double> angles = {0, 90, 90, 0};
  const CrossPlyNavier clt(p, angles, p.load_magnitude);
  const auto depths = damage_depths(p);
  std::vector<std::vector<PlyStress>> plane(columns.size());
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const auto w = clt.curvature(columns[c][0], columns[c][1]);
    for (const DamageDepth& d : depths) {
      const double angle = angles[d.interface ? d.layer + 1 : d.layer];
      const auto s = clt.stress(w, -(d.z + p.thickness / 2), angle);
      plane[c].push_back({{s[0], s[1], 0, 0, 0, s[2]}});
    }
  }
  const DamageMap theory = damage_map(p, columns, plane);

  // Hashin's modes in pairs, fibre and matrix: at the corners the twisting shear alone is
  // onset, in tension or compression as the sign of a vanishing sigma_22 falls (both theories
  // put it there, each on its own side).
  const auto pair_onset = [](const DamageMap& m, DamageMode tension, DamageMode compression) {
    return std::min(m.worst[mode_at(m, tension)].load_factor,
                    m.worst[mode_at(m, compression)].load_factor);
  };
  const DamageMode pairs[2][2] = {{DamageMode::fibre_tension, DamageMode::fibre_compression},
                                  {DamageMode::matrix_tension, DamageMode::matrix_compression}};
  for (const auto& pair : pairs) {
    const double f = pair_onset(fe, pair[0], pair[1]), t = pair_onset(theory, pair[0], pair[1]);
    EXPECT_NEAR(f / t, 1, 0.03) << mode_name(pair[0]) << " or " << mode_name(pair[1]);
  }
  std::size_t first_fe = 0, first_theory = 0;
  for (std::size_t m = 0; m < fe.modes.size(); ++m) {
    if (fe.modes[m] == DamageMode::delamination)
      continue;
    const Hotspot &f = fe.worst[m], &t = theory.worst[m];
    std::printf("first-ply [0/90]_s a/h = 100: %-18s onset %.4g Pa at (%.3f, %.3f) ply %u; "
                "laminate theory %.4g Pa at (%.3f, %.3f) ply %u (%+.2f %%)\n",
                mode_name(fe.modes[m]).c_str(), f.load_factor, f.x, f.y, f.layer, t.load_factor,
                t.x, t.y, t.layer, 100 * (f.load_factor / t.load_factor - 1));
    if (m >= 4) {
      EXPECT_NEAR(f.load_factor / t.load_factor, 1, 0.03) << mode_name(fe.modes[m]);
      continue;
    }
    if (f.load_factor < fe.worst[first_fe].load_factor)
      first_fe = m;
    if (t.load_factor < theory.worst[first_theory].load_factor)
      first_theory = m;
  }
  // The first ply to fail: its mode, its load factor within 3 %, its ply and place.
  EXPECT_NEAR(fe.worst[first_fe].load_factor / theory.worst[first_theory].load_factor, 1, 0.03);
  EXPECT_EQ(fe.modes[first_fe], theory.modes[first_theory]);
  const Hotspot &f = fe.worst[first_fe], &t = theory.worst[first_theory];
  // The symmetric laminate's mirror plies bend alike but one is in tension: the same ply.
  EXPECT_EQ(f.layer, t.layer);
  EXPECT_NEAR(f.x, t.x, 1e-12);
  EXPECT_NEAR(f.y, t.y, 1e-12);
}

// A plate, its layup and its load turned by 90 degrees about z (x' = b - y, y' = x, every ply
// at angle + 90) is the same plate: every mode's onset the same, at the turned place, to the
// round-off of a mesh numbered otherwise. Off-centre point forces on a rectangular [0/90/45]
// (no symmetry left to hide a mistake in the axes).
TEST(PlyDamage, APlateTurnedBy90DegreesWithItsLoadHasTheSameOnsets) {
  const double a = 0.2, b = 0.1;
  const std::vector<std::array<double, 2>> at = {
      {{0.070, 0.040}}, {{0.075, 0.040}}, {{0.070, 0.045}}, {{0.066, 0.037}}};
  DamageMap map[2];
  std::vector<std::array<double, 2>> columns[2];
  for (int turned = 0; turned < 2; ++turned) {
    PlateParameters p;
    p.layup = turned ? "[90/180/135]" : "[0/90/45]";
    p.length_x = turned ? b : a;
    p.length_y = turned ? a : b;
    p.thickness = 0.003;
    p.cells_x = turned ? 8 : 16;
    p.cells_y = turned ? 16 : 8;
    p.element_layers = 0;
    p.support = SupportType::simply_supported;
    const auto turn = [&](const std::array<double, 2>& q) {
      return turned ? std::array<double, 2>{{b - q[1], q[0]}} : q;
    };
    PlateModel plate(p);
    std::vector<PlateModel::Vector> points, forces;
    for (const auto& q : at) {
      const auto t = turn(q);
      points.push_back({{t[0], t[1], 0}});
      forces.push_back({{0, 0, -100}});
    }
    plate.solver().set_point_forces(
        [&] {
          std::vector<Point3> v;
          for (const auto& q : points)
            v.emplace_back(q[0], q[1], q[2]);
          return v;
        }(),
        [&] {
          std::vector<Tensor1> v;
          for (const auto& f : forces)
            v.push_back(Tensor1({f[0], f[1], f[2]}));
          return v;
        }());
    plate.solver().solve_static();
    for (int j = 0; j <= 8; ++j)
      for (int i = 0; i <= 16; ++i)
        columns[turned].push_back(turn({{a * i / 16, b * j / 8}}));
    map[turned] = plate.damage_at(columns[turned]);
  }
  ASSERT_EQ(map[0].modes, map[1].modes);
  for (std::size_t m = 0; m < map[0].modes.size(); ++m) {
    const Hotspot &h = map[0].worst[m], &t = map[1].worst[m];
    EXPECT_NEAR(t.load_factor / h.load_factor, 1, 1e-6) << mode_name(map[0].modes[m]);
    EXPECT_EQ(t.layer, h.layer) << mode_name(map[0].modes[m]);
    EXPECT_NEAR(t.x, b - h.y, 1e-12) << mode_name(map[0].modes[m]);
    EXPECT_NEAR(t.y, h.x, 1e-12) << mode_name(map[0].modes[m]);
    // Cell by cell, Hashin's modes in pairs: at the corners the stresses along and across the
    // fibres are of round-off size, and their signs put the twisting shear's index in tension
    // or in compression. Fibre compression has no shear term (Hashin 1980), so at the corners
    // the fibre pair itself jumps with that sign: the corners are left out of the fibre modes.
    const auto cell = [&](int turned, std::size_t k) {
      const std::size_t partner = m < 4 ? (m ^ 1u) : m;
      return std::max(map[turned].index[m][k], map[turned].index[partner][k]);
    };
    const auto corner = [&](std::size_t column) {
      const auto& c = columns[0][column];
      return (c[0] == 0 || c[0] == a) && (c[1] == 0 || c[1] == b);
    };
    const bool fibre = map[0].modes[m] == DamageMode::fibre_tension ||
                       map[0].modes[m] == DamageMode::fibre_compression;
    for (std::size_t k = 0; k < map[0].index[m].size(); ++k) {
      const std::size_t column = k / map[0].layers[m];
      if (fibre && corner(column))
        continue;
      EXPECT_NEAR(cell(1, k), cell(0, k), 1e-6 * cell(0, k) + 1e-12)
          << mode_name(map[0].modes[m]) << " at " << columns[0][column][0] << ", "
          << columns[0][column][1];
    }
  }
}

} // namespace
} // namespace softimpact::fem
