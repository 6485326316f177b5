// The impact run against conservation laws and the definitions of section 3 of the paper.
#include "coupling/impact_run.h"
#include "coupling/load_map.h"
#include "coupling/rigid_plane.h"
#include "coupling/window_average.h"
#include "dem/contact_law.h"
#include "dem/impactor_builder.h"
#include "test_bags.h"

#include <gtest/gtest.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <cmath>
#include <numeric>

using namespace softimpact;

namespace {

dem::DemSystem small_bag(double alpha, double radius = 4.0) {
  return test::carved_bag(radius, alpha);
}

dem::DemSystem single_grain() {
  dem::DemSystem s;
  s.particles.add(0, 0, 0, 1.0, 1.0, 1.0);
  return s;
}

// One grain (r = m = k = 1) dropped on the plane from `gap` above touching, windows of 1.
coupling::ImpactResult single_grain_impact(double alpha, double v, double dt, double gap,
                                           double stop_after_release) {
  dem::DemSystem s = single_grain();
  s.model.alpha = alpha;
  coupling::RigidPlane plane;
  coupling::ImpactParameters p;
  p.speed = v;
  p.dt = dt;
  p.gap = gap;
  p.window = 1.0;
  p.stop_after_release = stop_after_release;
  coupling::ImpactRun run(s, plane, p, 1.0);
  return run.run();
}

} // namespace

TEST(WindowAverage, AWindowHoldsTheImpulseVelocityVerletDeliversInIt) {
  // dt = 0.1, T = 1: steps 1..10 end in window 0 (t in (0, 1]), 11..20 in window 1. Velocity
  // Verlet delivers F(t_n) half before t_n and half after it, so a window is the trapezoid rule
  // over its steps, exact for a force linear in time: F = 1 + 3 t gives the integrals 2.5 and
  // 5.5 over the two windows.
  coupling::WindowAverage w(1.0, 0.1);
  EXPECT_EQ(w.per_window(), 10);
  for (long n = 0; n <= 20; ++n)
    w.add(n, 1.0 + 3.0 * (0.1 * n));
  ASSERT_EQ(w.size(), 2u); // the half that step 20 leaves for a third window is never delivered
  EXPECT_NEAR(w.force(0), 2.5, 1e-14);
  EXPECT_NEAR(w.force(1), 5.5, 1e-14);
  EXPECT_DOUBLE_EQ(w.time(0), 1.0);
  EXPECT_DOUBLE_EQ(w.time(1), 2.0);
  // The next step opens window 2 with that half; an event impulse lands whole in its step.
  w.add(21, 0.0, 0.25);
  EXPECT_NEAR(w.force(2), 0.5 * 0.1 * 7.0 + 0.25, 1e-14);
  EXPECT_THROW(coupling::WindowAverage(1.0, 0.3), std::invalid_argument);
}

TEST(ImpactRun, SingleGrainBounceMatchesTheClosedForm) {
  // One grain on the plane: impulse m v (1 + e), contact duration pi / w_d, rebound e v.
  const double alpha = 0.1, v = 0.02, dt = 0.01, stop_after_release = 5.0;
  const auto r = single_grain_impact(alpha, v, dt, 0.1, stop_after_release);
  const double e = dem::restitution(alpha);
  EXPECT_EQ(r.stop, coupling::StopReason::released);
  EXPECT_NEAR(r.impulse, v * (1 + e), 1e-3 * v);
  EXPECT_NEAR(r.rebound_velocity, e * v, 1e-3 * v);
  // Step resolution: first and last steps with the grain on the plane.
  EXPECT_NEAR(r.contact_time, dem::contact_duration(1, 1, alpha), 2 * dt);
  // Stop criterion: exactly Delta T_arret after the last contact step.
  EXPECT_NEAR(r.steps * dt, r.last_contact + stop_after_release, 1e-9);
}

TEST(ImpactRun, SingleGrainWindowsConvergeAtSecondOrderToTheClosedForm) {
  // One grain (m = 1, k = 1, damping ratio alpha) meets the plane at t0 = gap / v, inside a
  // window. In contact its upward velocity is u = -v e^(-alpha tau) (cos w_d tau - alpha / w_d
  // sin w_d tau), tau = t - t0, until the overlap closes at tau = pi / w_d; then e v. A window's
  // force is the momentum change over it, (u(b) - u(a)) / T. Velocity Verlet is second order
  // (with the event corrections at the contact's ends), and so must the windows be.
  const double alpha = 0.1, v = 0.02, gap = 0.1037, T = 1.0;
  const double wd = std::sqrt(1 - alpha * alpha), t0 = gap / v, tc = M_PI / wd;
  auto u = [&](double t) {
    const double tau = std::min(std::max(t - t0, 0.0), tc);
    return -v * std::exp(-alpha * tau) * (std::cos(wd * tau) - alpha / wd * std::sin(wd * tau));
  };
  std::vector<double> error;
  for (double dt : {0.02, 0.01, 0.005}) {
    const auto r = single_grain_impact(alpha, v, dt, gap, 2.0);
    double worst = 0;
    for (std::size_t k = 0; k < r.window_force.size(); ++k)
      worst = std::max(worst, std::abs(r.window_force[k] - (u((k + 1) * T) - u(k * T)) / T));
    error.push_back(worst / r.peak_force);
  }
  // Second order: a step four times shorter, an error about sixteen times smaller (the
  // step's force counted whole in the window where the step ends was first order: four).
  EXPECT_GT(error[0] / error[2], 10.0) << error[0] << " " << error[1] << " " << error[2];
  EXPECT_LT(error[2], 1e-4) << error[2];
}

TEST(ImpactRun, StopsAtTheStepCap) {
  dem::DemSystem s = single_grain();
  coupling::RigidPlane plane;
  coupling::ImpactParameters p;
  p.speed = 0.0; // never reaches the plane
  p.max_steps = 250;
  coupling::ImpactRun run(s, plane, p, 1.0);
  const auto r = run.run();
  EXPECT_EQ(r.stop, coupling::StopReason::max_steps);
  EXPECT_EQ(r.steps, 250);
  EXPECT_LT(r.first_contact, 0);
}

TEST(ImpactRun, ImpulseEqualsMomentumChangeOfTheBagInEveryWindow) {
  for (double alpha : {0.01, 0.9}) {
    dem::DemSystem s = small_bag(alpha);
    coupling::RigidPlane plane;
    coupling::ImpactParameters p;
    p.speed = 0.02;
    coupling::ImpactRun run(s, plane, p, 4.0);
    const long per_window = coupling::steps_per_window(p.window, p.dt);
    std::vector<double> at_edges; // the bag's momentum at t_1, t_2, ...
    run.set_step_observer([&](long n, const coupling::TargetStep&) {
      if (n % per_window == 0)
        at_edges.push_back(dem::momentum(s.particles).z);
    });
    const auto r = run.run();
    ASSERT_GT(r.impulse, 0);
    // The target is the bag's only external force: the bag's momentum change over a window is
    // the window's impulse, to round-off (window_average.h).
    const double scale = r.total_mass * p.speed;
    double before = -scale; // every grain launched at -v0
    ASSERT_GE(at_edges.size(), 3u);
    for (std::size_t k = 0; k < at_edges.size() && k < r.window_force.size(); ++k) {
      EXPECT_NEAR(r.window_force[k] * p.window, at_edges[k] - before, 1e-11 * scale)
          << "alpha " << alpha << ", window " << k;
      before = at_edges[k];
    }
    EXPECT_NEAR(r.impulse / r.momentum_change, 1.0, 1e-9) << "alpha " << alpha;
    // The windows add up to the same impulse.
    const double windows =
        std::accumulate(r.window_force.begin(), r.window_force.end(), 0.0) * p.window;
    EXPECT_NEAR(windows / r.impulse, 1.0, 1e-9);
    // Physical bounds: between a plastic (M v) and an elastic (2 M v) bounce.
    EXPECT_GT(r.impulse, r.total_mass * p.speed);
    EXPECT_LT(r.impulse, 2 * r.total_mass * p.speed);
    EXPECT_GE(r.rebound_velocity, 0);
    EXPECT_LT(r.rebound_velocity, p.speed);
  }
}

TEST(ImpactRun, EnergyLedgerClosesAndConvergesWithTheStep) {
  // kinetic + elastic + dissipated stays equal to the initial energy, to an error that is
  // second order in dt.
  auto closure = [](double dt) {
    dem::DemSystem s = small_bag(0.3);
    coupling::RigidPlane plane;
    coupling::ImpactParameters p;
    p.speed = 0.02;
    p.dt = dt;
    p.check_every = 10;
    coupling::ImpactRun run(s, plane, p, 4.0);
    return run.run().ledger_max_error;
  };
  const double e1 = closure(0.1), e2 = closure(0.05);
  EXPECT_LT(e1, 0.02);
  EXPECT_LT(e2, e1 / 2.5); // order 2 gives 4; events and sampling leave some slack
}

TEST(ImpactRun, RefusesAnUnstableStepAndCatchesABlowUp) {
  dem::DemSystem s = small_bag(0.01);
  coupling::RigidPlane plane;
  coupling::ImpactParameters p;
  p.dt = 2.0;
  p.window = 100;
  try {
    coupling::ImpactRun run(s, plane, p, 4.0);
    FAIL() << "dt = 2 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("critical"), std::string::npos) << e.what();
  }
  p.allow_unstable_dt = true;
  p.speed = 0.05;
  coupling::ImpactRun run(s, plane, p, 4.0);
  try {
    run.run();
    FAIL() << "no blow-up detected at dt = 2";
  } catch (const coupling::BlowUpError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("step"), std::string::npos) << m;
    EXPECT_NE(m.find("particle"), std::string::npos) << m;
  }
}

TEST(LoadMap, RingsAndGridKeepTheTotalAndThePlace) {
  coupling::LoadMapParameters lp;
  lp.ring_width = 1.0;
  lp.rings = 10;
  lp.cell = 2.0;
  lp.cells_per_side = 10;
  coupling::LoadMap map(lp, 1.0, 0.5);
  // Steps of 0.5 in windows of 1: force 3 at (0.5, 0) at t = 0.5, inside window 0; 1 at
  // (0, 2.5) at t = 1, the edge, half in each window; 4 at (-3, -3) at t = 1.5, in window 1.
  map.add(1, {{0, 0.5, 0.0, 0, 0, 0, -3.0}});
  map.add(2, {{1, 0.0, 2.5, 0, 0, 0, -1.0}});
  map.add(3, {{2, -3.0, -3.0, 0, 0, 0, -4.0}});
  ASSERT_EQ(map.windows(), 2u);
  EXPECT_NEAR(map.window_force(0), (3.0 * 0.5 + 1.0 * 0.25) / 1.0, 1e-15);
  EXPECT_NEAR(map.window_force(1), (1.0 * 0.25 + 4.0 * 0.5) / 1.0, 1e-15);
  EXPECT_NEAR(map.ring_force(0, 0), 1.5, 1e-15);
  EXPECT_NEAR(map.ring_force(0, 2), 0.25, 1e-15);
  EXPECT_NEAR(map.ring_force(1, 2), 0.25, 1e-15);
  EXPECT_NEAR(map.ring_force(1, 4), 2.0, 1e-15); // r = 4.24
  // Grid cells: 10 cells of 2 from -10 to 10; (0.5, 0) in (5, 5), (-3, -3) in (3, 3).
  EXPECT_NEAR(map.cell_force(0, 5, 5), 1.5, 1e-15);
  EXPECT_NEAR(map.cell_force(0, 5, 6), 0.25, 1e-15);
  EXPECT_NEAR(map.cell_force(1, 5, 6), 0.25, 1e-15);
  EXPECT_NEAR(map.cell_force(1, 3, 3), 2.0, 1e-15);
}

TEST(ImpactRun, SmallBagEndToEndLoadMapMatchesTheForce) {
  dem::DemSystem s = small_bag(0.01, 5.0);
  coupling::RigidPlane plane;
  coupling::ImpactParameters p;
  coupling::LoadMapParameters lp;
  lp.rings = 20;
  lp.cells_per_side = 20;
  coupling::LoadMap map(lp, p.window, p.dt);
  coupling::ImpactRun run(s, plane, p, 5.0);
  run.set_load_map(&map);
  const auto r = run.run();
  EXPECT_EQ(r.stop, coupling::StopReason::released);
  ASSERT_EQ(map.windows() <= r.window_force.size(), true);
  for (std::size_t k = 0; k < map.windows(); ++k)
    EXPECT_NEAR(map.window_force(k), r.window_force[k], 1e-12 * r.peak_force) << k;
  EXPECT_GT(r.peak_force, 0);
  EXPECT_GT(r.t_max, 0);
  EXPECT_LT(r.t_max, r.contact_time + p.window);
}

TEST(ImpactRun, OneAndTwoThreadsGiveBitIdenticalForces) {
  // The forces are summed in an order set by fixed blocks (system.h), whichever thread adds
  // them and whether directly or from a halo record: the number of threads must not change a
  // single bit. The bag is
  // small, so the thread threshold and the block size are lowered to make threads run (each
  // a share of 12 blocks, resized as they go) and the neighbour list be built by both.
  std::vector<double> history[3];
  for (int threads : {1, 2}) {
    dem::DemSystem s = small_bag(0.01, 5.0);
    s.parallel_threshold = 0;
    s.grains_per_block = s.particles.size() / 12;
    s.set_threads(threads);
    coupling::RigidPlane plane;
    coupling::ImpactParameters p;
    coupling::ImpactRun run(s, plane, p, 5.0);
    history[threads - 1] = run.run().step_force;
#ifdef _OPENMP
    EXPECT_EQ(s.threads_used(), threads);
#endif
  }
  {
    // Two threads asked for, but run inside an active parallel region with nesting off:
    // OpenMP gives a team of one, which must then do both threads' shares.
    dem::DemSystem s = small_bag(0.01, 5.0);
    s.parallel_threshold = 0;
    s.grains_per_block = s.particles.size() / 12;
    s.set_threads(2);
    coupling::RigidPlane plane;
    coupling::ImpactParameters p;
    coupling::ImpactRun run(s, plane, p, 5.0);
#ifdef _OPENMP
    omp_set_max_active_levels(1);
#pragma omp parallel num_threads(2)
    if (omp_get_thread_num() == 0)
      history[2] = run.run().step_force;
    EXPECT_EQ(s.threads_used(), 1);
#else
    history[2] = run.run().step_force;
#endif
  }
  ASSERT_EQ(history[0], history[2]);
  ASSERT_EQ(history[0].size(), history[1].size());
  for (std::size_t n = 0; n < history[0].size(); ++n)
    ASSERT_EQ(history[0][n], history[1][n]) << "step " << n;
}
