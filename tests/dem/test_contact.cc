// Contact laws against the closed forms of docs/oracles.md (linear spring-dashpot, contact
// while the overlap is positive).
#include "dem/contact_law.h"
#include "dem/forces.h"
#include "dem/stability.h"
#include "dem/system.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace softimpact::dem;

namespace {

// Crossing time of a linearly interpolated sign change between (t0, a) and (t1, b).
double crossing(double t0, double a, double t1, double b) {
  return t0 + (t1 - t0) * a / (a - b);
}

struct BounceResult {
  double duration, restitution;
};

// One particle on the plane z = 0: k = K_i, m = m_i.
BounceResult wall_bounce(double k, double m, double alpha, double dt) {
  DemSystem s;
  s.particles.add(0, 0, 1.0 + 0.05, 1.0, m, k);
  s.particles.vz[0] = -0.1;
  s.model.alpha = alpha;
  const PlaneWall plane{0, 0, 1, 0};
  s.initialise_forces();
  double t = 0, t_in = -1, t_out = -1, prev = 1.0 - s.particles.z[0];
  for (int n = 0; n < 1000000 && t_out < 0; ++n) {
    s.begin_step(dt);
    s.compute_internal_forces();
    add_wall_forces(s.particles, s.step_context(), plane, s.model);
    s.end_step(dt);
    const double delta = 1.0 - s.particles.z[0];
    if (prev <= 0 && delta > 0)
      t_in = crossing(t, prev, t + dt, delta);
    if (prev > 0 && delta <= 0)
      t_out = crossing(t, prev, t + dt, delta);
    prev = delta;
    t += dt;
  }
  return {t_out - t_in, s.particles.vz[0] / 0.1};
}

} // namespace

TEST(ContactLaw, SeriesStiffnessAndEquivalentMass) {
  // Eq. 4 and 7: two springs in series, reduced mass.
  EXPECT_DOUBLE_EQ(series_stiffness(2.0, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(series_stiffness(1.0, 3.0), 0.75);
  EXPECT_DOUBLE_EQ(equivalent_mass(2.0, 6.0), 1.5);
  EXPECT_DOUBLE_EQ(damping_coefficient(0.5, 4.0, 1.0), 2.0);
  EXPECT_NEAR(restitution(0.1), 0.7292, 1e-4); // docs/oracles.md
}

TEST(ContactLaw, PairForceUsesSeriesStiffness) {
  // A static overlap of 0.01 between K = 1 and K = 3 grains: |F| = 0.75 * 0.01 on each,
  // opposite, along the line of centres.
  DemSystem s;
  s.particles.add(0, 0, 0, 1.0, 1.0, 1.0);
  s.particles.add(0.6, 0, 1.99 * 0.8, 1.0, 2.0, 3.0);
  const double d = std::hypot(0.6, 1.99 * 0.8), delta = 2.0 - d;
  s.initialise_forces();
  const auto& p = s.particles;
  const double f = 0.75 * delta;
  EXPECT_NEAR(p.fx[1], f * 0.6 / d, 1e-15);
  EXPECT_NEAR(p.fz[1], f * 1.99 * 0.8 / d, 1e-15);
  EXPECT_NEAR(p.fx[0], -p.fx[1], 1e-18);
  EXPECT_NEAR(p.fz[0], -p.fz[1], 1e-18);
  EXPECT_NEAR(s.last_contacts().elastic_energy, 0.5 * 0.75 * delta * delta, 1e-18);
}

TEST(WallBounce, ContactTimeAndRestitutionMatchClosedForm) {
  for (double alpha : {0.0, 0.1, 0.5}) {
    for (double k : {1.0, 4.0}) {
      const double m = 1.0;
      const BounceResult r = wall_bounce(k, m, alpha, 0.01);
      const double tc = contact_duration(k, m, alpha);
      EXPECT_NEAR(r.duration / tc, 1.0, 1e-3) << "alpha " << alpha << " k " << k;
      EXPECT_NEAR(r.restitution, restitution(alpha), 1e-3) << "alpha " << alpha << " k " << k;
    }
  }
}

TEST(ParticlePair, ContactTimeAndRestitutionMatchClosedForm) {
  // Unequal masses and stiffnesses: k = K1 K2 / (K1 + K2), m = m1 m2 / (m1 + m2).
  const double K1 = 1.0, K2 = 2.0, m1 = 1.0, m2 = 3.0, alpha = 0.2, dt = 0.01, v = 0.1;
  DemSystem s;
  s.particles.add(0, 0, 0, 1.0, m1, K1);
  s.particles.add(2.05, 0, 0, 1.0, m2, K2);
  s.particles.vx[0] = v;
  s.model.alpha = alpha;
  s.initialise_forces();
  double t = 0, t_in = -1, t_out = -1;
  auto delta = [&] { return 2.0 - (s.particles.x[1] - s.particles.x[0]); };
  double prev = delta();
  for (int n = 0; n < 100000 && t_out < 0; ++n) {
    s.begin_step(dt);
    s.compute_internal_forces();
    s.end_step(dt);
    const double d = delta();
    if (prev <= 0 && d > 0)
      t_in = crossing(t, prev, t + dt, d);
    if (prev > 0 && d <= 0)
      t_out = crossing(t, prev, t + dt, d);
    prev = d;
    t += dt;
  }
  const double k = series_stiffness(K1, K2), m = equivalent_mass(m1, m2);
  EXPECT_NEAR((t_out - t_in) / contact_duration(k, m, alpha), 1.0, 1e-3);
  const double e = (s.particles.vx[1] - s.particles.vx[0]) / v;
  EXPECT_NEAR(e, restitution(alpha), 1e-3);
  // Momentum is exchanged through equal and opposite forces: conserved to round-off.
  EXPECT_NEAR(m1 * s.particles.vx[0] + m2 * s.particles.vx[1], m1 * v, 1e-15);
}

TEST(Convergence, VelocityVerletIsSecondOrderWithDamping) {
  // A grain pressed into the plane, still in contact at T: the damped oscillator
  // delta'' + 2 alpha w delta' + w^2 delta = 0 has a closed form.
  const double alpha = 0.2, k = 1.0, m = 1.0, d0 = 0.01, dd0 = 0.05, T = 1.5;
  const double w = std::sqrt(k / m), wd = w * std::sqrt(1 - alpha * alpha);
  const double exact = std::exp(-alpha * w * T) *
                       (d0 * std::cos(wd * T) + (dd0 + alpha * w * d0) / wd * std::sin(wd * T));
  auto run = [&](double dt) {
    DemSystem s;
    s.particles.add(0, 0, 1.0 - d0, 1.0, m, k);
    s.particles.vz[0] = -dd0;
    s.model.alpha = alpha;
    const PlaneWall plane{0, 0, 1, 0};
    s.initialise_forces();
    add_wall_forces(s.particles, s.step_context(), plane, s.model);
    const int steps = static_cast<int>(std::lround(T / dt));
    for (int n = 0; n < steps; ++n) {
      s.begin_step(dt);
      s.compute_internal_forces();
      add_wall_forces(s.particles, s.step_context(), plane, s.model);
      s.end_step(dt);
    }
    return std::abs((1.0 - s.particles.z[0]) - exact);
  };
  const double e1 = run(0.02), e2 = run(0.01), e3 = run(0.005);
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.1);
  EXPECT_NEAR(std::log2(e2 / e3), 2.0, 0.1);
}

TEST(Joint, WorksInTensionOnly) {
  // Two grains 2.5 apart at rest length 2.5: no contact (radii 1), no joint force when the
  // joint is compressed, k_series * stretch when stretched.
  DemSystem s;
  s.particles.add(0, 0, 0, 1.0, 1.0, 1.0);
  s.particles.add(2.4, 0, 0, 1.0, 1.0, 3.0);
  s.joints.add(0, 1, 2.5, series_stiffness(1.0, 3.0));
  s.initialise_forces();
  EXPECT_EQ(s.particles.fx[0], 0.0);
  EXPECT_EQ(s.particles.fx[1], 0.0);
  s.particles.x[1] = 2.6;
  s.initialise_forces();
  EXPECT_NEAR(s.particles.fx[0], 0.75 * 0.1, 1e-15);  // pulled towards 1
  EXPECT_NEAR(s.particles.fx[1], -0.75 * 0.1, 1e-15); // pulled towards 0
  EXPECT_NEAR(s.last_joints().elastic_energy, 0.5 * 0.75 * 0.01, 1e-15);
}

TEST(Stability, VerletFailsAboveOmegaDtTwo) {
  // Two unit grains joined at their contact distance: compressed they push through the
  // contact, stretched they pull through the joint, both with k = 1/2, so the pair is one
  // linear oscillator of reduced mass 1/2 and w = 1. Stable for w dt < 2, unbounded above.
  auto amplitude_growth = [](double dt) -> double {
    DemSystem s;
    s.particles.add(0, 0, 0, 1.0, 1.0, 1.0);
    s.particles.add(2.1, 0, 0, 1.0, 1.0, 1.0);
    s.joints.add(0, 1, 2.0, 0.5);
    s.model.alpha = 0;
    s.initialise_forces();
    double worst = 0;
    for (int n = 0; n < 2000; ++n) {
      s.begin_step(dt);
      s.compute_internal_forces();
      s.end_step(dt);
      worst = std::max(worst, std::abs(s.particles.x[1] - s.particles.x[0] - 2.0));
      if (!std::isfinite(worst) || worst > 1e6)
        return INFINITY;
    }
    return worst / 0.1;
  };
  EXPECT_LT(amplitude_growth(1.9), 10.0);
  EXPECT_EQ(amplitude_growth(2.1), INFINITY);
}

TEST(Stability, EstimateIsBelowTheSingleContactLimit) {
  ParticleSet p;
  p.add(0, 0, 0, 1.0, 1.0, 1.0);
  p.add(3, 0, 0, 0.8, 0.512, 1.0);
  JointSet j;
  const StabilityEstimate e = estimate_critical_time_step(p, j, true);
  // Lightest grain against the plane: w = sqrt(1 / 0.512); a packing can only be stiffer.
  EXPECT_NEAR(e.single_contact_dt, 2.0 * std::sqrt(0.512), 1e-12);
  EXPECT_LT(e.critical_dt, e.single_contact_dt);
  EXPECT_GT(e.critical_dt, 0.1); // the paper's dt = 0.1 must pass for unit grains
}
