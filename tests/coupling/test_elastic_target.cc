// A deformable target through the exchange, against closed forms and conservation laws
// (docs/oracles.md: the two-degree-of-freedom impact, the impulse and energy balances).
#include "coupling/elastic_target.h"
#include "coupling/impact_run.h"
#include "coupling/spring_mass.h"
#include "dem/impactor_builder.h"
#include "test_bags.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace softimpact;

namespace {

// DEM units equal to SI: the spring-mass numbers below are in r_moy, M_moy, K_moy, T_c.
const coupling::PhysicalScales unit_scales{1.0, 1.0, 1.0};

dem::DemSystem single_grain() {
  dem::DemSystem s;
  s.particles.add(0, 0, 0, 1.0, 1.0, 1.0); // r = m = K = 1
  s.model.alpha = 0;
  return s;
}

// Mass m on a contact spring k meets a plane of mass M on a spring K at speed v0: the contact
// force of the two normal modes (x1 the grain, x2 the plane, both downward, from rest at
// touch: m x1'' = -k (x1 - x2), M x2'' = k (x1 - x2) - K x2).
struct TwoDof {
  double w[2], amp[2];
  TwoDof(double m, double k, double M, double K, double v0) {
    const double a = m * M, b = -(m * (k + K) + M * k), c = k * K;
    const double disc = std::sqrt(b * b - 4 * a * c);
    const double w2[2] = {(-b - disc) / (2 * a), (-b + disc) / (2 * a)};
    double r[2];
    for (int i = 0; i < 2; ++i) {
      w[i] = std::sqrt(w2[i]);
      r[i] = (k - w2[i] * m) / k; // x2 / x1 in mode i
    }
    // x = sum c_i (1, r_i) sin(w_i t), x'(0) = (v0, 0).
    const double c0 = v0 * r[1] / (r[1] - r[0]) / w[0], c1 = -v0 * r[0] / (r[1] - r[0]) / w[1];
    amp[0] = k * c0 * (1 - r[0]);
    amp[1] = k * c1 * (1 - r[1]);
  }
  double force(double t) const { return amp[0] * std::sin(w[0] * t) + amp[1] * std::sin(w[1] * t); }
  double contact_end() const { // first zero after the start
    double t = 1e-3;
    while (force(t) > 0)
      t += 1e-3;
    double lo = t - 1e-3, hi = t;
    for (int k = 0; k < 60; ++k)
      (force(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
    return lo;
  }
};

constexpr double plate_mass = 1.5, plate_stiffness = 0.8, v0 = 0.02, gap = 0.1;

// Largest error of the contact force over the first contact, relative to its peak.
double two_dof_error(double dt, long rate, std::vector<double>* history = nullptr) {
  dem::DemSystem s = single_grain();
  coupling::SpringMass body(plate_stiffness, plate_mass);
  coupling::ElasticTarget target(body, unit_scales, rate);
  coupling::ImpactParameters p;
  p.speed = v0;
  p.dt = dt;
  p.gap = gap;
  p.window = 1.0;
  p.stop_after_release = 1.0;
  const TwoDof exact(1.0, 1.0, plate_mass, plate_stiffness, v0);
  const double t0 = gap / v0, tc = exact.contact_end();
  p.max_steps = static_cast<long>((t0 + tc) / dt);
  coupling::ImpactRun run(s, target, p, 1.0);
  const auto r = run.run();
  double err = 0, peak = 0;
  for (std::size_t n = 0; n < r.step_force.size(); ++n) {
    const double t = n * dt - t0;
    if (t < 0 || t > tc)
      continue;
    err = std::max(err, std::abs(r.step_force[n] - exact.force(t)));
    peak = std::max(peak, exact.force(t));
  }
  if (history)
    *history = r.step_force;
  return err / peak;
}

} // namespace

TEST(SpringMassTarget, SingleGrainMatchesTheTwoDegreeOfFreedomSolutionAtSecondOrder) {
  const double e1 = two_dof_error(0.02, 1), e2 = two_dof_error(0.01, 1),
               e3 = two_dof_error(0.005, 1);
  EXPECT_LT(e3, 1e-3);
  // Second order: halving the step divides the error by about 4.
  EXPECT_GT(e1 / e2, 3.2);
  EXPECT_LT(e1 / e2, 4.8);
  EXPECT_GT(e2 / e3, 3.2);
  EXPECT_LT(e2 / e3, 4.8);
}

TEST(SpringMassTarget, CouplingRateErrorFallsAtSecondOrder) {
  // The target stepping every n DEM steps: its error against n = 1 at the same DEM step. A
  // scheme of second order in the target's step Delta = n dt differs from n = 1 by
  // c (Delta^2 - dt^2), so d_n / (n^2 - 1) is the same for every n.
  const double dt = 0.005;
  std::vector<double> ref;
  two_dof_error(dt, 1, &ref);
  auto diff = [&](long n) {
    std::vector<double> h;
    two_dof_error(dt, n, &h);
    double e = 0, peak = 0;
    for (std::size_t k = 0; k < std::min(h.size(), ref.size()); ++k) {
      e = std::max(e, std::abs(h[k] - ref[k]));
      peak = std::max(peak, std::abs(ref[k]));
    }
    return e / peak / (n * n - 1.0);
  };
  const double c2 = diff(2);
  for (long n : {4, 8, 16}) {
    EXPECT_GT(diff(n) / c2, 0.8) << "rate " << n;
    EXPECT_LT(diff(n) / c2, 1.25) << "rate " << n;
  }
  // And the whole error against the closed form stays below 1 % up to n = 32.
  EXPECT_LT(two_dof_error(dt, 32), 1e-2);
}

namespace {

// A small bag (R = 4, about 270 grains, M about 270) on a plane of comparable mass whose
// spring is as stiff as the bag's contact: the target matters.
coupling::ImpactResult bag_on_spring(double dt, double alpha, long rate,
                                     coupling::SpringMass& body) {
  dem::DemSystem s = test::carved_bag(4.0, alpha);
  coupling::ElasticTarget target(body, unit_scales, rate);
  coupling::ImpactParameters p;
  p.speed = 0.02;
  p.dt = dt;
  p.gap = 3.0; // R + e + the largest grain radius stays below R + 3: clear of the face
  p.window = 10.0;
  p.stop_after_release = 20.0;
  p.check_every = 10;
  coupling::ImpactRun run(s, target, p, 4.0);
  return run.run();
}

} // namespace

TEST(SpringMassTarget, BagImpulseEqualsTheTargetsAtEveryRate) {
  for (long rate : {1L, 3L}) {
    coupling::SpringMass body(0.1, 30.0); // soft: the bag's peak falls by about 10 %
    const auto r = bag_on_spring(0.1, 0.01, rate, body);
    ASSERT_EQ(r.stop, coupling::StopReason::released);
    ASSERT_GT(r.momentum_change, 0);
    EXPECT_NEAR(r.target_impulse / r.momentum_change, 1.0, 1e-9) << "rate " << rate;
    // The plane moved: the target took part.
    double most = 0;
    for (const auto& l : r.ledger)
      most = std::max(most, l.target_kinetic + l.target_strain);
    EXPECT_GT(most, 0.01 * r.incident_energy);
  }
}

TEST(SpringMassTarget, LedgerWithTheTargetsEnergyClosesAtSecondOrder) {
  // Impactor kinetic + contact and joint elastic + dissipated + target kinetic and strain is
  // the incident energy; the target's energy is the work its loads did on it.
  double err[2];
  const double steps[2] = {0.1, 0.05};
  for (int k = 0; k < 2; ++k) {
    coupling::SpringMass body(2.0, 300.0);
    const auto r = bag_on_spring(steps[k], 0.01, 1, body);
    err[k] = r.ledger_max_error;
    for (const auto& s : r.ledger)
      EXPECT_NEAR(s.target_work, s.target_kinetic + s.target_strain, 1e-9 * r.incident_energy);
  }
  EXPECT_LT(err[0], 0.01);
  EXPECT_LT(err[1], err[0] / 2.5); // order 2 gives 4; events and sampling leave some slack
}

TEST(SpringMassTarget, RefusesARatePastTheStableRangeAndFailsThereWhenAllowed) {
  // The grain's contact frequency is 1 / T_c; dt = 0.005: a rate of 100 is Delta omega = 0.5,
  // allowed; 160 (0.8) is refused; allowed explicitly, the exchange diverges there.
  auto run = [](long rate, bool allow) {
    dem::DemSystem s = single_grain();
    coupling::SpringMass body(plate_stiffness, plate_mass);
    coupling::ElasticTarget target(body, unit_scales, rate);
    coupling::ImpactParameters p;
    p.speed = v0;
    p.dt = 0.005;
    p.gap = gap;
    p.window = 1.0;
    p.stop_after_release = 1.0;
    p.max_steps = 4000;
    p.allow_unstable_dt = allow;
    coupling::ImpactRun r(s, target, p, 1.0);
    return r.run();
  };
  EXPECT_NO_THROW(run(100, false));
  EXPECT_THROW(run(160, false), std::invalid_argument);
  EXPECT_THROW(run(160, true), coupling::BlowUpError);
}
