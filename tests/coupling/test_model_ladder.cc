// auto's rule: the contact-time estimate against a run it was not fitted to, and the rung it
// picks against the series-spring closed form and the regime it assumes.
#include "coupling/impact_run.h"
#include "coupling/model_ladder.h"
#include "coupling/rigid_plane.h"
#include "test_bags.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace softimpact;

namespace {
// The default coupled scene's figures (docs/coupling.md): a 0.0973 kg bag on the composite
// coupon, contact 1.65 ms, first period 0.232 ms, stiffnesses 3.5e5 and 5.5e6 N/m.
coupling::LadderCriteria coupon(double plate_stiffness = 5.54e6, double first_period = 2.32e-4) {
  coupling::LadderCriteria c;
  c.impactor_mass = 0.0973;
  c.plate_mass = 0.0596;
  c.contact_time = 1.65e-3;
  c.first_period = first_period;
  c.bag_stiffness = 3.52e5;
  c.plate_stiffness = plate_stiffness;
  return c;
}
} // namespace

namespace {
double rigid_contact_time(double speed) {
  dem::DemSystem s = test::carved_bag(9.0, 0.01, 14);
  coupling::RigidPlane plane;
  coupling::ImpactParameters p;
  p.speed = speed;
  p.dt = 0.1;
  p.window = 10.0;
  p.stop_force_fraction = 0.01; // as the paper's runs: lingering grains do not count
  coupling::ImpactRun run(s, plane, p, 9.0);
  return run.run().contact_time;
}
} // namespace

TEST(ModelLadder, ContactTimeEstimateScalesWithSpeedOnABagItWasNotFittedTo) {
  // Fitted to the paper's runs (R = 9 to 23, v0 = 0.005 to 0.02, bags from the 32^3 cube,
  // within 6 % of each); its prefactor belongs to that cube. On an R = 9 bag from a 14^3 cube,
  // the speed law must still hold: t_c(0.01) / t_c(0.02) = 2^0.839, to 10 %.
  const double slow = rigid_contact_time(0.01), fast = rigid_contact_time(0.02);
  const double expected =
      coupling::expected_contact_time(9.0, 0.01) / coupling::expected_contact_time(9.0, 0.02);
  std::cout << "contact times " << slow << " and " << fast << " T_c: ratio " << slow / fast
            << ", expected " << expected << "\n";
  EXPECT_NEAR(slow / fast / expected, 1.0, 0.10);
}

TEST(ModelLadder, RigidPlaneErrorBoundsTheSeriesSpringsAndPicksTheCheapestWithin) {
  const coupling::LadderCriteria c = coupon();
  ASSERT_TRUE(c.quasi_static());
  const auto e = coupling::expected_errors(c);
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e.front().rung, "rigid plane");
  // v0 sqrt(k_bag M) on the rigid plane against v0 sqrt(k M) on the plate, k the series
  // stiffness of bag and plate: the estimate is at least that (the plate's inertia lowers the
  // peak further), and no cheaper rung is picked where the rigid plane's is within.
  const double series = 3.52e5 * 5.54e6 / (3.52e5 + 5.54e6);
  EXPECT_GE(e.front().error, std::sqrt(3.52e5 / series) - 1);
  EXPECT_EQ(coupling::choose_rung(c, 0.01).rung, "plate");
  EXPECT_EQ(coupling::choose_rung(c, 0.025).rung, "modal plate");
  EXPECT_EQ(coupling::choose_rung(c, e.front().error).rung, "rigid plane");
  // A plate a thousand times stiffer is the rigid plane to 3e-5.
  EXPECT_EQ(coupling::choose_rung(coupon(5.54e9), 0.001).rung, "rigid plane");
  // The measured rungs are not trusted off the measured settings.
  coupling::LadderCriteria coarse = c;
  coarse.rate = 3;
  EXPECT_EQ(coupling::choose_rung(coarse, 0.025).rung, "plate");
  coarse = c;
  coarse.modal_cutoff = 20e3;
  EXPECT_TRUE(std::isinf(coupling::expected_errors(coarse)[2].error));
}

TEST(ModelLadder, EstimatesBoundWhatTheStiffnessStudyMeasured) {
  // docs/coupled_experiment.md: the test-3 bag over 8 to 48 seeds at 20 and 13 m/s on four
  // plates, the criteria the runs printed, and each rung's measured peak difference from the
  // full plate (mean, standard error; per cent). A rule that claims less than it measured is
  // wrong.
  struct Measured {
    double stiffness_ratio, mass_ratio, periods, rigid, rigid_se, spring, spring_se, modal,
        modal_se;
  };
  const Measured study[] = {{0.0637, 1.63, 7.12, 2.99, 0.81, -5.94, 0.49, 0.15, 0.40},
                            {0.382, 3.26, 4.03, 26.98, 1.13, -5.83, 0.46, -0.43, 0.49},
                            {2.68, 6.53, 2.14, 65.37, 2.90, -25.21, 0.23, 0.20, 0.33},
                            {0.259, 1.85, 3.73, 27.69, 1.16, -2.24, 0.33, -0.35, 0.31},
                            {0.0309, 1.63, 10.2, -0.48, 0.55, -2.11, 0.43, -0.66, 0.45},
                            {0.185, 3.27, 5.79, 18.79, 1.16, -6.43, 0.42, 0.52, 0.32},
                            {1.3, 6.53, 3.07, 45.22, 1.96, -19.73, 0.26, -0.33, 0.30},
                            {0.126, 1.85, 5.35, 15.34, 0.97, -4.74, 0.51, 0.84, 0.44}};
  // Each rung's claim against |mean| + se times one standard error.
  auto check = [](const Measured& m, double se) {
    coupling::LadderCriteria c = coupon();
    c.plate_stiffness = c.bag_stiffness / m.stiffness_ratio;
    c.plate_mass = c.impactor_mass / m.mass_ratio;
    c.first_period = c.contact_time / m.periods;
    ASSERT_TRUE(c.quasi_static());
    const auto e = coupling::expected_errors(c);
    EXPECT_GE(100 * e[0].error, std::abs(m.rigid) + se * m.rigid_se) << m.stiffness_ratio;
    EXPECT_GE(100 * e[1].error, std::abs(m.spring) + se * m.spring_se) << m.stiffness_ratio;
    EXPECT_GE(100 * e[2].error, std::abs(m.modal) + se * m.modal_se) << m.stiffness_ratio;
  };
  for (const Measured& m : study)
    check(m, 1);
  // At 5 m/s the contact lasts 5.3 ms and the per-seed differences spread more: 16 to 24 bags
  // give standard errors of 0.9 to 1.5 % and cannot bound a 1 or 2 % claim. There the rule
  // must not be contradicted: no measured mean beyond its claim by more than one standard
  // error. (On the 4 mm coupon, 24 bags put the rigid plane at +1.81 +- 1.12 % against the
  // rule's 0.93 %: 0.8 standard errors above it, docs/coupled_experiment.md.)
  const Measured slow[] = {{0.00621, 1.63, 22.8, 1.81, 1.12, -0.58, 1.18, 1.34, 1.19},
                           {0.0253, 1.85, 11.9, 0.90, 0.94, -2.22, 0.86, -0.42, 0.90},
                           {0.0373, 3.26, 12.9, 3.10, 1.35, -0.98, 1.11, 1.67, 1.48},
                           {0.262, 6.53, 6.85, 26.81, 1.92, -9.06, 0.61, 1.30, 0.70}};
  for (const Measured& m : slow)
    check(m, -1);
}

TEST(ModelLadder, ShortContactsAreLeftToThePlate) {
  // Contact within one first period, not a small mass: the plate's inertia answers, so no
  // reduced rung is trusted, however stiff the plate.
  const coupling::LadderCriteria c = coupon(5.54e9, 1.0e-3);
  EXPECT_FALSE(c.quasi_static());
  const auto pick = coupling::choose_rung(c, 0.5);
  EXPECT_EQ(pick.rung, "plate");
  EXPECT_NE(coupling::describe(c, pick).find("dynamic"), std::string::npos);
  EXPECT_THROW(coupling::choose_rung(c, 0.0), std::invalid_argument);
}

TEST(ModelLadder, SmallMassImpactMeetsThePointImpedance) {
  // Olsson's small mass (ratio below 0.23): the rigid plane's error is that of the bag's
  // mass-spring against the dashpot 8 sqrt(D rho h). For a clamped circular plate of radius a,
  // k = 16 pi D / a^2 and omega_1 = 10.216 / a^2 sqrt(D / rho h): an aluminium disc, 2 mm thick,
  // a = 50 mm, gives the impedance from D and rho h directly.
  const double E = 70e9, nu = 0.33, h = 0.002, rho = 2700, a = 0.05;
  const double D = E * h * h * h / (12 * (1 - nu * nu));
  coupling::LadderCriteria c;
  c.impactor_mass = 0.001;
  c.plate_mass = rho * h * M_PI * a * a; // 0.042 kg
  c.plate_stiffness = 16 * M_PI * D / (a * a);
  c.first_period = 2 * M_PI / (10.216 / (a * a) * std::sqrt(D / (rho * h)));
  c.contact_time = 5 * c.first_period;
  c.bag_stiffness = 3e4;
  ASSERT_TRUE(c.small_mass());
  EXPECT_NEAR(c.plate_impedance() / (8 * std::sqrt(D * rho * h)), 1.0, 1e-3);
  const double zeta = std::sqrt(3e4 * 0.001) / (2 * 8 * std::sqrt(D * rho * h));
  const auto e = coupling::expected_errors(c);
  // The plate's peak is the rigid one damped by exp(-pi zeta / 2).
  EXPECT_NEAR(e.front().error, 1 / std::exp(-M_PI * zeta / 2) - 1, 1e-5);
  EXPECT_EQ(coupling::choose_rung(c, 0.05).rung, "rigid plane");
  EXPECT_EQ(coupling::choose_rung(c, 1e-4).rung, "plate");
}

TEST(ModelLadder, CriteriaSayWhereThePlatesStiffnessWasTaken) {
  coupling::LadderCriteria c = coupon();
  const coupling::LadderChoice pick = coupling::choose_rung(c, 0.01);
  const std::string centre = coupling::describe(c, pick);
  EXPECT_NE(centre.find("N/m at the impact point (ratio"), std::string::npos) << centre;
  c.impact_point = {{0.03, -0.01}};
  const std::string off = coupling::describe(c, pick);
  EXPECT_NE(off.find("at the impact point, (30, -10) mm from the window's centre"),
            std::string::npos)
      << off;
}

TEST(ModelLadder, ModalRungIsNotTrustedWithStifferGrainsThanTheStudys) {
  // The study ran the paper's glass beads; with grains 5 times stiffer the modal rung's ledger
  // closed to only 1.8e-2 on the default coupon, and 10 times stiffer it diverged
  // (docs/coupling.md), so its measured error is not carried to them.
  coupling::LadderCriteria c = coupon();
  EXPECT_EQ(c.contact_stiffness, coupling::studied_contact_stiffness);
  EXPECT_EQ(coupling::choose_rung(c, 0.025).rung, "modal plate");
  c.contact_stiffness = 3 * coupling::studied_contact_stiffness;
  const auto e = coupling::expected_errors(c);
  EXPECT_TRUE(std::isinf(e[2].error)) << e[2].basis;
  EXPECT_NE(e[2].basis.find("contact stiffness"), std::string::npos) << e[2].basis;
  EXPECT_EQ(coupling::choose_rung(c, 0.025).rung, "plate");
}
