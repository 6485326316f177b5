// The explicit exchange with a face that answers within its step without inertia (the modal
// rung's residual flexibility), against the theory of coupling/exchange_stability.h: the
// exchange number is the largest eigenvalue of K G (two closed forms), the exchange diverges
// once it passes 2, and the relaxed face holds at any stiffness and meets the closed form of
// the grain on a spring in series with its contact.
#include "coupling/elastic_target.h"
#include "coupling/exchange_stability.h"
#include "coupling/impact_run.h"
#include "coupling/modal_plate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace softimpact;

namespace {

// A 2 x 1 cell face: 5 x 3 = 15 nodes.
coupling::InterfaceMesh small_face() {
  return coupling::InterfaceMesh({-1.0, 0.0, 1.0}, {-0.5, 0.5});
}

// The estimate after `steps` updates on the same contacts (each update continues the last).
double converged_number(const coupling::InterfaceMesh& face, const std::vector<double>& g,
                        const std::vector<coupling::FaceContact>& contacts, int steps = 60) {
  coupling::ExchangeNumber number;
  double rho = 0;
  for (int k = 0; k < steps; ++k)
    rho = number.update(face, g, contacts);
  return rho;
}

} // namespace

TEST(ExchangeNumber, IsTheLargestEigenvalueOfTheContactsStiffnessTimesTheFlexibility) {
  const coupling::InterfaceMesh face = small_face();
  const std::size_t n = face.size();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-1.0, 1.0), uy(-0.5, 0.5), uk(0.5, 2.0);
  std::vector<coupling::FaceContact> contacts;
  double total = 0;
  for (int c = 0; c < 12; ++c) {
    contacts.push_back({ux(rng), uy(rng), uk(rng)});
    total += contacts.back().stiffness;
  }
  // A face that moves as one, G = g 1 1^T: K G has the single eigenvalue g 1^T K 1, and the
  // shape functions sum to 1 wherever a contact is, so it is g times the contacts' total.
  const double g = 0.01;
  EXPECT_NEAR(converged_number(face, std::vector<double>(n * n, g), contacts) / (g * total), 1.0,
              1e-9);
  // Nodes that do not talk, G = g I, and contacts on nodes: K is diagonal, so the number is g
  // times the most stiffness on one node (nodes 3 and 7 of the face: 1 + 2.5 and 4).
  std::vector<double> diagonal(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    diagonal[i * n + i] = g;
  const std::vector<coupling::FaceContact> on_nodes = {{face.node_x(3), face.node_y(3), 1.0},
                                                       {face.node_x(3), face.node_y(3), 2.5},
                                                       {face.node_x(7), face.node_y(7), 4.0}};
  EXPECT_NEAR(converged_number(face, diagonal, on_nodes) / (g * 4.0), 1.0, 1e-9);
  // No contact, no number.
  EXPECT_EQ(converged_number(face, diagonal, {}), 0.0);
}

namespace {

// n grains (radius, mass and stiffness 1, no damping, apart from each other) dropped on a face
// that moves as one through the flexibility g alone (no mode: massless), so that the exchange
// number is n g (a unit grain's k is 1). DEM units are SI here.
struct MasslessRun {
  coupling::ImpactResult result;
  double most_number = 0; // the face's estimate of the exchange number, its largest
  bool diverged = false;
};

MasslessRun grains_on_a_massless_face(int n, double number, bool relax) {
  coupling::ModalPlate body(coupling::InterfaceMesh(), {}, {}, {number / n}, 1.0);
  body.relax_when_needed(relax);
  coupling::ElasticTarget target(body, coupling::PhysicalScales{1.0, 1.0, 1.0}, 1);
  dem::DemSystem s;
  for (int i = 0; i < n; ++i)
    s.particles.add(3.0 * i, 0, 0, 1.0, 1.0, 1.0);
  s.model.alpha = 0;
  coupling::ImpactParameters p;
  p.speed = 0.02;
  p.dt = 0.02;
  p.gap = 0.02;
  p.window = 1.0;
  p.stop_after_release = 1.0;
  p.check_every = 10;
  coupling::ImpactRun run(s, target, p, 1.0);
  MasslessRun r;
  run.set_step_observer([&](long, const coupling::TargetStep&) {
    r.most_number = std::max(r.most_number, body.exchange_number());
  });
  try {
    r.result = run.run();
  } catch (const coupling::BlowUpError&) {
    r.diverged = true;
  }
  return r;
}

} // namespace

TEST(ExchangeStability, GrainsOnAMasslessFaceDivergeOncePastTheEdge) {
  // Unrelaxed, the theory's edge is n k g = 2 whatever the number of grains: below it the run
  // ends with its ledger within the Ledger limit (the first-order error of the lagged face,
  // about 2 % at dt = 0.02), just above it the ledger passes the limit within the contact.
  for (int n : {1, 4}) {
    SCOPED_TRACE(n);
    const MasslessRun below = grains_on_a_massless_face(n, 1.9, false);
    ASSERT_FALSE(below.diverged);
    EXPECT_LT(below.result.ledger_max_error, 0.05);
    EXPECT_NEAR(below.most_number / 1.9, 1.0, 1e-9); // one node: K G is the number itself
    EXPECT_TRUE(grains_on_a_massless_face(n, 2.1, false).diverged);
  }
}

TEST(ExchangeStability, ARelaxedFaceHoldsAtAnyNumberAndMeetsTheSeriesSpring) {
  // Relaxed, beta = 1 / rho keeps beta rho at 1, within the relaxed iteration's edge of 2: the
  // run holds far past the plain edge, its ledger no worse than half as much again as the
  // stable unrelaxed run's (the lag's own error), and the grain meets the face as its contact
  // spring in series with the face's, k / (1 + k g): a half period pi sqrt(1 + k g). The lag
  // of 1 / beta steps shortens the contact by up to a few per cent at k g = 30.
  const double baseline = grains_on_a_massless_face(1, 1.0, false).result.ledger_max_error;
  for (double number : {3.0, 8.0, 30.0}) {
    SCOPED_TRACE(number);
    const MasslessRun r = grains_on_a_massless_face(1, number, true);
    ASSERT_FALSE(r.diverged);
    EXPECT_LT(r.result.ledger_max_error, 1.5 * baseline);
    EXPECT_NEAR(r.result.contact_time / (M_PI * std::sqrt(1 + number)), 1.0, 0.05);
  }
}
