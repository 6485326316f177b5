// Time integration: Newmark energy conservation, the explicit stability limit and its guard,
// and the same transient on 1 and on 2 ranks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fem/plate_solver.h"
#include "plate_test_util.h"

using namespace softimpact::fem;
using dealii::Utilities::MPI::this_mpi_process;

namespace {
PlateParameters small_plate() {
  // a/h = 25, coarse: dynamics tests check the integrators, not the plate theory.
  PlateParameters p = test::isotropic_square(0.1, 0.004, 4, SupportType::simply_supported);
  return p;
}

// Released from the static deflection under a uniform load: free vibration of known energy.
void deflect_statically(PlateSolver& plate) {
  plate.set_load_pattern(plate.assemble_static_load());
  plate.set_pattern_scale(1.0);
  plate.solve_static();
  plate.set_pattern_scale(0.0);
}
} // namespace

TEST(Dynamics, NewmarkFreeVibrationConservesEnergy) {
  PlateSolver plate(small_plate(), MPI_COMM_WORLD);
  deflect_statically(plate);
  const double e0 = plate.strain_energy();
  ASSERT_GT(e0, 0.0);
  const double t1 = 1.0 / plate.compute_modes(1)[0];
  plate.start_dynamics(TimeMethod::newmark, t1 / 20); // far above the explicit limit
  double worst = 0;
  for (int n = 0; n < 200; ++n) {
    plate.advance();
    const double e = plate.kinetic_energy() + plate.strain_energy();
    worst = std::max(worst, std::abs(e - e0) / e0);
  }
  std::printf("Newmark free vibration, 200 steps of T1/20: max |dE|/E0 = %.2e\n", worst);
  EXPECT_LT(worst, 1e-8);
  EXPECT_GT(plate.kinetic_energy(), 0.0); // it did move
}

TEST(Dynamics, NewmarkEnergyEqualsWorkOfThePulse) {
  PlateParameters p = small_plate();
  PlateSolver plate(p, MPI_COMM_WORLD);
  std::vector<Point3> c;
  std::vector<Tensor1> f;
  if (this_mpi_process(MPI_COMM_WORLD) == 0) {
    c = {Point3(0.05, 0.05, 0.0)};
    f = {Tensor1()};
    f[0][2] = -1.0;
  }
  plate.set_load_pattern(plate.assemble_point_forces(c, f));
  plate.start_dynamics(TimeMethod::newmark, 2e-6);
  for (int n = 0; n < 100; ++n) {
    const double t = plate.time() + 1e-6;
    plate.set_pattern_scale(1e3 * std::exp(-0.5 * std::pow((t - 5e-5) / 1e-5, 2)));
    plate.advance();
  }
  const double e = plate.kinetic_energy() + plate.strain_energy();
  EXPECT_NEAR(e / plate.work_received(), 1.0, 1e-8);
}

TEST(Dynamics, ExplicitIsStableBelowAndDivergesAboveTheCriticalStep) {
  PlateParameters p = small_plate();
  p.enforce_critical_step = false; // this test shows what the guard prevents
  double growth[2];
  const double factors[2] = {0.9, 1.5};
  for (int k = 0; k < 2; ++k) {
    PlateSolver plate(p, MPI_COMM_WORLD);
    deflect_statically(plate);
    const double e0 = plate.strain_energy();
    plate.start_dynamics(TimeMethod::explicit_central_difference,
                         factors[k] * plate.critical_time_step());
    double worst = 0;
    for (int n = 0; n < 1000 && worst < 1e6; ++n) {
      plate.advance();
      worst = std::max(worst, (plate.kinetic_energy() + plate.strain_energy()) / e0);
    }
    growth[k] = worst;
    std::printf("explicit at %.1f x dt_crit (%.3e s): max E/E0 = %.3e\n", factors[k],
                plate.critical_time_step(), worst);
  }
  EXPECT_LT(growth[0], 1.05);
  EXPECT_GT(growth[1], 1e6);
}

TEST(Dynamics, ExplicitGuardRefusesAnUnstableStep) {
  PlateSolver plate(small_plate(), MPI_COMM_WORLD); // guard on by default
  const double dt_crit = plate.critical_time_step();
  // Thickness-mode estimate (docs/coupled_scene.md): about 0.41 h_z / c for Q2 + Lobatto.
  const double c = thickness_wave_speed(isotropic_stiffness(71.7e9, 0.33), 2810.0);
  std::printf("critical step %.4e s = %.3f h_z/c\n", dt_crit, dt_crit * c / 0.004);
  try {
    plate.start_dynamics(TimeMethod::explicit_central_difference, 1.5 * dt_crit);
    FAIL() << "an unstable step was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the estimated critical step"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(plate.start_dynamics(TimeMethod::explicit_central_difference, 0.9 * dt_crit));
}

// On 2 ranks: the transient on MPI_COMM_WORLD against the same one on each rank alone.
TEST(Dynamics, SameTransientOnOneAndTwoRanks) {
  PlateParameters p = small_plate();
  p.cells_x = 6;
  p.cells_y = 4;
  p.length_y = 0.08;
  const unsigned int rank = this_mpi_process(MPI_COMM_WORLD);
  for (const TimeMethod m : {TimeMethod::newmark, TimeMethod::explicit_central_difference}) {
    std::vector<std::vector<Tensor1>> u_hist, v_hist; // [world, self]
    for (MPI_Comm comm : {MPI_COMM_WORLD, MPI_COMM_SELF}) {
      PlateSolver plate(p, comm);
      const bool root = this_mpi_process(comm) == 0;
      std::vector<Point3> c, probes;
      std::vector<Tensor1> f;
      if (root) {
        c = {Point3(0.05, 0.04, 0.0)};
        f = {Tensor1()};
        f[0][2] = -1.0;
        probes = {Point3(0.05, 0.04, 0.0), Point3(0.021, 0.033, 0.0), Point3(0.09, 0.07, -0.002)};
      }
      plate.set_load_pattern(plate.assemble_point_forces(c, f));
      const double dt = 2.0e-7; // below the explicit limit of this mesh (2.6e-7 s)
      plate.start_dynamics(m, dt);
      u_hist.emplace_back();
      v_hist.emplace_back();
      for (int n = 0; n < 150; ++n) {
        const double t = plate.time() + 0.5 * dt;
        plate.set_pattern_scale(1e3 * std::exp(-0.5 * std::pow((t - 2e-5) / 5e-6, 2)));
        plate.advance();
        const auto u = plate.displacement_at(probes);
        const auto v = plate.velocity_at(probes);
        u_hist.back().insert(u_hist.back().end(), u.begin(), u.end());
        v_hist.back().insert(v_hist.back().end(), v.begin(), v.end());
      }
    }
    if (rank != 0)
      continue;
    for (const auto* h : {&u_hist, &v_hist}) {
      ASSERT_EQ((*h)[0].size(), (*h)[1].size());
      double scale = 0, diff = 0;
      for (std::size_t i = 0; i < (*h)[0].size(); ++i) {
        scale = std::max(scale, (*h)[1][i].norm());
        diff = std::max(diff, ((*h)[0][i] - (*h)[1][i]).norm());
      }
      std::printf("%s %s: max |world - self| / max|self| = %.2e (max|self| = %.3e)\n", to_string(m),
                  h == &u_hist ? "displacement" : "velocity", diff / scale, scale);
      EXPECT_GT(scale, 0.0);
      EXPECT_LT(diff, 1e-10 * scale);
    }
  }
}

namespace {
struct History {
  std::vector<double> t, w;
  // Linear interpolation (the methods step with different dt).
  double at(double time) const {
    if (time <= t.front())
      return w.front();
    for (std::size_t i = 1; i < t.size(); ++i)
      if (time <= t[i])
        return w[i - 1] + (w[i] - w[i - 1]) * (time - t[i - 1]) / (t[i] - t[i - 1]);
    return w.back();
  }
};

// The transient of docs/plate.md on a coarse coupon: Gaussian pulse (1 kN, sigma 10 us at
// 50 us) at the top-face centre of the aluminium coupon clamped over its window; mid-plane
// centre deflection.
History gaussian_pulse_run(TimeMethod method, double dt, double f_cut = 50e3, bool single = false) {
  PlateParameters p;
  p.explicit_values = single ? StiffnessValues::single : StiffnessValues::double_precision;
  p.material = MaterialType::isotropic;
  p.cells_x = 8;
  p.cells_y = 6;
  p.frequency_cutoff = f_cut;
  PlateSolver plate(p, MPI_COMM_WORLD);
  const bool root = this_mpi_process(MPI_COMM_WORLD) == 0;
  std::vector<Point3> c, probe;
  std::vector<Tensor1> f;
  if (root) {
    c = {Point3(0.075, 0.05, 0.0)};
    probe = {Point3(0.075, 0.05, -0.002)};
    f = {Tensor1()};
    f[0][2] = -1.0;
  }
  plate.set_load_pattern(plate.assemble_point_forces(c, f));
  plate.start_dynamics(method, dt);
  History h;
  const double end = 1.5e-4;
  while (plate.time() < end - 1e-12) {
    const double t = plate.time() + 0.5 * dt;
    plate.set_pattern_scale(1e3 * std::exp(-0.5 * std::pow((t - 5e-5) / 1e-5, 2)));
    plate.advance();
    const auto u = plate.displacement_at(probe);
    h.t.push_back(plate.time());
    h.w.push_back(root ? u[0][2] : 0.0);
  }
  return h;
}

double relative_difference(const History& a, const History& ref) {
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < ref.t.size(); ++i) {
    diff = std::max(diff, std::abs(a.at(ref.t[i]) - ref.w[i]));
    scale = std::max(scale, std::abs(ref.w[i]));
  }
  return diff / scale;
}
} // namespace

// Tolerances of docs/plate.md: explicit (lumped mass, 0.9 dt_crit) within 3 % of the fine
// Newmark reference (the lumping changes the discrete system), Newmark at 5x the explicit
// limit within 1 %, modal (cut-off 50 kHz + static correction) within 1 %.
TEST(Dynamics, ThreeMethodsAgreeOnTheGaussianPulse) {
  const History ref = gaussian_pulse_run(TimeMethod::newmark, 1e-7);
  PlateParameters probe;
  probe.material = MaterialType::isotropic;
  probe.cells_x = 8;
  probe.cells_y = 6;
  const double dt_crit = PlateSolver(probe, MPI_COMM_WORLD).critical_time_step();
  const double e_explicit = relative_difference(
      gaussian_pulse_run(TimeMethod::explicit_central_difference, 0.9 * dt_crit), ref);
  const double e_newmark =
      relative_difference(gaussian_pulse_run(TimeMethod::newmark, 5 * dt_crit), ref);
  const double e_modal =
      relative_difference(gaussian_pulse_run(TimeMethod::modal, 5 * dt_crit), ref);
  std::printf(
      "Gaussian pulse vs Newmark dt=1e-7: explicit %.2e, Newmark(5 dt_crit) %.2e, modal %.2e\n",
      e_explicit, e_newmark, e_modal);
  EXPECT_LT(e_explicit, 0.03);
  EXPECT_LT(e_newmark, 0.01);
  EXPECT_LT(e_modal, 0.01);
}

// The explicit step's stiffness values in float (Transient/Explicit stiffness values = single)
// against double, on the aluminium coupon 4 mm thick. Each value is within 2^-24 of itself, but
// a plate's bending stiffness is what is left of entries far larger (about (L/h)^2, L the
// plate's length, h its thickness: 37.5^2 here), so the deflection moves by more than 2^-24:
// measured 2.5e-4 of its largest value (and 3.3e-3 at 2 mm, 6e-3 at 1 mm; the 4 mm laminate
// 1.9e-4), within 2^-24 (L/h)^2 times 4. The test holds that bound, and that the values were
// rounded at all; docs/plate.md says why float is not the default.
TEST(Dynamics, FloatStiffnessValuesMoveTheBendingResponseByMoreThanTheirRounding) {
  PlateParameters probe;
  probe.material = MaterialType::isotropic;
  probe.cells_x = 8;
  probe.cells_y = 6;
  const double dt = 0.9 * PlateSolver(probe, MPI_COMM_WORLD).critical_time_step();
  const History in_double =
      gaussian_pulse_run(TimeMethod::explicit_central_difference, dt, 50e3, false);
  const History in_float =
      gaussian_pulse_run(TimeMethod::explicit_central_difference, dt, 50e3, true);
  const double slenderness = std::max(probe.length_x, probe.length_y) / probe.thickness;
  const double moved = relative_difference(in_float, in_double),
               bound = 4 * std::ldexp(slenderness * slenderness, -24);
  std::printf("float against double values: %.2e of the largest deflection (bound %.2e)\n", moved,
              bound);
  EXPECT_LT(moved, bound);
  EXPECT_GT(moved, 1e-13); // the values were rounded
}
