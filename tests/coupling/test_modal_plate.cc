// The modal rung's body on its own, against closed forms: one mode is a mass on a spring, the
// residual flexibility alone is a static spring, and the modes take exactly the work of their
// step-constant loads.
#include "coupling/modal_plate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

using namespace softimpact;

namespace {
// A 2 x 1 cell face: 5 x 3 = 15 nodes.
coupling::InterfaceMesh small_face() {
  return coupling::InterfaceMesh({-1.0, 0.0, 1.0}, {-0.5, 0.5});
}

// A symmetric flexibility on n nodes, diagonally dominant (so positive), and `modes` mode
// shapes, drawn in that order from rng.
struct RandomBody {
  std::vector<double> g;
  std::vector<std::vector<double>> shape;
};
RandomBody random_body(std::size_t n, std::size_t modes, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomBody b{std::vector<double>(n * n), std::vector<std::vector<double>>(modes)};
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j <= i; ++j)
      b.g[j * n + i] = b.g[i * n + j] = (i == j ? 2e-3 : 0.0) + 1e-4 * u(rng);
  for (auto& s : b.shape)
    for (std::size_t i = 0; i < n; ++i)
      s.push_back(u(rng));
  return b;
}
} // namespace

TEST(ModalPlate, OneModeIsAMassOnASpring) {
  // A face that moves as one (shape 1/sqrt(m) on every node) under a step load F from rest:
  // w(t) = F / k (1 - cos(omega t)), with F the sum of the nodal forces.
  const coupling::InterfaceMesh face = small_face();
  const std::size_t n = face.size();
  const double m = 2.0, k = 800.0, omega = std::sqrt(k / m), dt = 0.013;
  coupling::ModalPlate body(face, {omega}, {std::vector<double>(n, 1.0 / std::sqrt(m))},
                            std::vector<double>(n * n, 0.0), m);
  std::vector<double> f(n, 0.0);
  f[3] = 1.5;
  f[7] = 2.5; // F = 4
  std::vector<double> w, v;
  double worst = 0;
  for (int step = 1; step <= 400; ++step) {
    body.advance(dt, f);
    body.surface(w, v);
    const double t = step * dt, exact = 4.0 / k * (1 - std::cos(omega * t));
    worst = std::max(worst, std::abs(w[11] - exact));
    EXPECT_NEAR(v[0], 4.0 / k * omega * std::sin(omega * t), 1e-12);
  }
  EXPECT_LT(worst, 1e-14);
  EXPECT_NEAR(body.kinetic_energy() + body.strain_energy(), body.work_received(), 1e-14);
}

TEST(ModalPlate, ResidualFlexibilityAloneIsAStaticSpring) {
  // No mode: the face follows the load at once, w = G f, with strain energy f.G f / 2 and no
  // kinetic energy. G: a symmetric positive matrix.
  const coupling::InterfaceMesh face = small_face();
  const std::size_t n = face.size();
  std::vector<double> g(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      g[j * n + i] = 1e-3 / (1.0 + std::abs(double(i) - double(j)));
  coupling::ModalPlate body(face, {}, {}, g, 1.0);
  std::vector<double> f(n, 0.0), w, v;
  f[2] = 3.0;
  f[9] = -1.0;
  body.advance(0.01, f);
  body.surface(w, v);
  double fgf = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double expected = g[2 * n + i] * 3.0 - g[9 * n + i];
    EXPECT_NEAR(w[i], expected, 1e-18);
    EXPECT_EQ(v[i], 0.0); // massless: it carries no velocity into the contact's dashpot
    fgf += f[i] * expected;
  }
  EXPECT_NEAR(body.strain_energy(), 0.5 * fgf, 1e-18);
  EXPECT_EQ(body.kinetic_energy(), 0.0);
}

TEST(ModalPlate, ModesTakeExactlyTheWorkOfTheirLoads) {
  // Each mode is integrated exactly for its step-constant load, so its energy changes by the
  // load's work f . (w_{n+1} - w_n) to round-off, for any load sequence.
  const coupling::InterfaceMesh face = small_face();
  const std::size_t n = face.size();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> omega = {30.0, 75.0, 140.0};
  std::vector<std::vector<double>> shape(3, std::vector<double>(n));
  for (auto& s : shape)
    for (double& x : s)
      x = u(rng);
  coupling::ModalPlate body(face, omega, shape, std::vector<double>(n * n, 0.0), 1.0);
  std::vector<double> f(n);
  for (int step = 0; step < 500; ++step) {
    for (double& x : f)
      x = u(rng);
    body.advance(0.004, f);
  }
  const double e = body.kinetic_energy() + body.strain_energy();
  EXPECT_GT(e, 0.0);
  EXPECT_NEAR(e / body.work_received(), 1.0, 1e-12);
}

TEST(ModalPlate, RefusesInconsistentModes) {
  const coupling::InterfaceMesh face = small_face();
  const std::size_t n = face.size();
  const std::vector<double> g(n * n, 0.0);
  EXPECT_THROW(coupling::ModalPlate(face, {1.0}, {}, g, 1.0), std::invalid_argument);
  EXPECT_THROW(coupling::ModalPlate(face, {-1.0}, {std::vector<double>(n, 1.0)}, g, 1.0),
               std::invalid_argument);
  EXPECT_THROW(coupling::ModalPlate(face, {}, {}, std::vector<double>(n, 0.0), 1.0),
               std::invalid_argument);
  coupling::ModalPlate body(face, {}, {}, g, 1.0);
  EXPECT_THROW(body.advance(0.1, std::vector<double>(n + 1, 0.0)), std::invalid_argument);
}

TEST(ModalPlate, ResidualPartStoresItsWorkLessHalfTheLoadStepsEnergy) {
  // The modes take their loads' work exactly; the massless part jumps to G f_n at each step,
  // so the work f_n . (G f_n - G f_{n-1}) exceeds its energy change f.G f / 2 by exactly
  // (f_n - f_{n-1}).G (f_n - f_{n-1}) / 2 (G symmetric): the sum of those over the steps is
  // what the body's work exceeds its energy by.
  const coupling::InterfaceMesh face = small_face();
  const std::size_t n = face.size();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const RandomBody b = random_body(n, 2, rng);
  const std::vector<double>& g = b.g;
  coupling::ModalPlate body(face, {40.0, 90.0}, b.shape, g, 1.0);
  std::vector<double> f(n, 0.0), previous(n, 0.0);
  double excess = 0;
  for (int step = 0; step < 300; ++step) {
    for (double& x : f)
      x = u(rng);
    body.advance(0.003, f);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        excess += 0.5 * (f[i] - previous[i]) * g[j * n + i] * (f[j] - previous[j]);
    previous = f;
  }
  const double energy = body.kinetic_energy() + body.strain_energy();
  EXPECT_GT(excess, 0.0);
  EXPECT_NEAR((body.work_received() - energy) / excess, 1.0, 1e-10);
  // The body counts that loss as its own (the ledger's body dissipation).
  EXPECT_NEAR(body.dissipated_energy() / excess, 1.0, 1e-10);
}

TEST(ModalPlate, ARelaxedResidualLosesWhatItsWorkExceedsItsEnergyAndNeverGains) {
  // Contacts stiff enough against G (an exchange number of 4) relax the load G answers,
  // L~ += beta (f - L~) with beta = 1 / 4: the residual part then is a spring behind a dashpot,
  // whose step loses beta (1 - beta / 2) (f - L~).G (f - L~) >= 0. Work = kinetic + strain +
  // dissipated at every step, and the dissipation never falls.
  const coupling::InterfaceMesh face = small_face();
  const std::size_t n = face.size();
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const RandomBody b = random_body(n, 1, rng);
  const std::vector<double>& g = b.g;
  coupling::ModalPlate body(face, {60.0}, b.shape, g, 1.0);
  // One contact on node 7 with k = 4 / G_77: the number is 4 (K has that node alone).
  const double k = 4.0 / g[7 * n + 7];
  body.take_face_contacts({{face.node_x(7), face.node_y(7), k}});
  EXPECT_NEAR(body.relaxation(), 0.25, 1e-12);
  std::vector<double> f(n, 0.0);
  double lost = 0;
  for (int step = 0; step < 200; ++step) {
    for (double& x : f)
      x = u(rng);
    body.advance(0.003, f);
    const double energy = body.kinetic_energy() + body.strain_energy();
    EXPECT_NEAR(body.work_received(), energy + body.dissipated_energy(),
                1e-12 * (std::abs(body.work_received()) + energy));
    EXPECT_GE(body.dissipated_energy(), lost - 1e-15);
    lost = body.dissipated_energy();
  }
  EXPECT_GT(lost, 0.0);
}
