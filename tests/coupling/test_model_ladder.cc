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

TEST(ModelLadder, RigidPlaneErrorIsTheSeriesSpringsAndPicksTheCheapestWithin) {
  const coupling::LadderCriteria c = coupon();
  ASSERT_TRUE(c.quasi_static());
  const auto e = coupling::expected_errors(c);
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e.front().rung, "rigid plane");
  // v0 sqrt(k M) with k the series stiffness of bag and plate, against v0 sqrt(k_bag M).
  const double series = 3.52e5 * 5.54e6 / (3.52e5 + 5.54e6);
  EXPECT_NEAR(e.front().error, 1 - std::sqrt(series / 3.52e5), 1e-12);
  EXPECT_EQ(coupling::choose_rung(c, 0.01).rung, "plate");
  EXPECT_EQ(coupling::choose_rung(c, 0.05).rung, "rigid plane");
  // A plate a thousand times stiffer is the rigid plane to 3e-5.
  EXPECT_EQ(coupling::choose_rung(coupon(5.54e9), 0.001).rung, "rigid plane");
}

TEST(ModelLadder, ShortContactsAreNotLeftToTheQuasiStaticRungs) {
  // Contact within one first period: the plate's inertia answers, so neither the rigid plane
  // nor the spring is trusted, however stiff the plate.
  const coupling::LadderCriteria c = coupon(5.54e9, 1.0e-3);
  EXPECT_FALSE(c.quasi_static());
  const auto pick = coupling::choose_rung(c, 0.2);
  EXPECT_EQ(pick.rung, "modal plate");
  EXPECT_EQ(coupling::choose_rung(c, 0.001).rung, "plate");
  EXPECT_NE(coupling::describe(c, pick).find("dynamic"), std::string::npos);
  EXPECT_THROW(coupling::choose_rung(c, 0.0), std::invalid_argument);
}
