// Checkpoints of an impact run: a run saved between steps and restored into a new run (new
// system, target and map, as a resumed process makes them) ends with the uninterrupted run's
// results, bit for bit, whatever the step and the threads.
#include "coupling/elastic_target.h"
#include "coupling/impact_run.h"
#include "coupling/load_map.h"
#include "coupling/modal_plate.h"
#include "coupling/rigid_plane.h"
#include "coupling/spring_mass.h"
#include "test_bags.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

using namespace softimpact;

namespace {

struct Interrupted {};

coupling::LoadMapParameters small_map() {
  coupling::LoadMapParameters lp;
  lp.rings = 20;
  lp.cells_per_side = 20;
  return lp;
}

struct Outcome {
  coupling::ImpactResult r;
  std::vector<double> rings;
};

Outcome outcome(const coupling::ImpactResult& r, const coupling::LoadMap& map) {
  Outcome o{r, {}};
  for (std::size_t k = 0; k < map.windows(); ++k)
    for (int ring = 0; ring < map.parameters().rings; ++ring)
      o.rings.push_back(map.ring_force(k, ring));
  return o;
}

// The bag of radius R in 12 blocks of grains (which fix the order of the force sums), so that
// two threads have shares to run.
dem::DemSystem bag(double radius, double alpha, int threads) {
  dem::DemSystem s = test::carved_bag(radius, alpha);
  s.parallel_threshold = 0;
  s.grains_per_block = s.particles.size() / 12;
  s.set_threads(threads);
  return s;
}

// What the bag hits, made anew for each run (as a resumed process makes it).
struct Scene {
  double radius = 5.0, alpha = 0.01;
  coupling::ImpactParameters p;
  std::function<std::unique_ptr<coupling::Target>()> target = [] {
    return std::make_unique<coupling::RigidPlane>();
  };
};

// The scene's run, saved after step `at` (0: never) and continued from that state by a
// second run on `threads`.
Outcome run(const Scene& sc, long at, int threads = 1) {
  const coupling::ImpactParameters& p = sc.p;
  std::string state;
  {
    dem::DemSystem s = bag(sc.radius, sc.alpha, 1);
    const auto target = sc.target();
    coupling::LoadMap map(small_map(), p.window, p.dt);
    coupling::ImpactRun first(s, *target, p, sc.radius);
    first.set_load_map(&map);
    first.set_between_steps([&](long n) {
      if (n != at)
        return;
      dem::StateWriter w;
      first.save_state(w);
      state = w.bytes();
      throw Interrupted{};
    });
    try {
      const coupling::ImpactResult r = first.run();
      if (at == 0)
        return outcome(r, map);
    } catch (const Interrupted&) {
    }
  }
  EXPECT_FALSE(state.empty()) << "the run ended before step " << at;
  dem::DemSystem s = bag(sc.radius, sc.alpha, threads);
  const auto target = sc.target();
  coupling::LoadMap map(small_map(), p.window, p.dt);
  coupling::ImpactRun second(s, *target, p, sc.radius);
  second.set_load_map(&map);
  dem::StateReader r(state);
  second.restore_state(r);
  EXPECT_TRUE(r.at_end());
  return outcome(second.run(), map);
}

// A deformable target with the body it owns.
template <class Body> struct Owned final : coupling::Target {
  template <class... A>
  Owned(long rate, A&&... a)
      : body(std::forward<A>(a)...), target(body, coupling::PhysicalScales{1.0, 1.0, 1.0}, rate) {}
  Body body;
  coupling::ElasticTarget target;
  std::string name() const override { return target.name(); }
  void prepare(double dt) override { target.prepare(dt); }
  void move_surface(double t) override { target.move_surface(t); }
  void add_contact_forces(dem::ParticleSet& p, dem::StepContext v, const dem::ContactModel& m,
                          coupling::TargetStep& out) override {
    target.add_contact_forces(p, v, m, out);
  }
  void take_impulses(const std::vector<dem::ImpulseCorrection>& e, const dem::ParticleSet& p,
                     double dt) override {
    target.take_impulses(e, p, dt);
  }
  coupling::TargetEnergy energy() const override { return target.energy(); }
  double impulse_taken() const override { return target.impulse_taken(); }
  long exchange_period() const override { return target.exchange_period(); }
  bool can_checkpoint() const override { return target.can_checkpoint(); }
  void save_state(dem::StateWriter& w) const override { target.save_state(w); }
  void restore_state(dem::StateReader& r) override { target.restore_state(r); }
};

// A bag of radius 4 on a soft plane of comparable mass, or on a face of two modes with a
// residual flexibility, exchanged every 3 steps: the target moves under it.
Scene on_a_body(bool modal) {
  Scene sc;
  sc.radius = 4.0;
  sc.p.window = 10.0;
  sc.p.stop_after_release = 20.0;
  sc.p.check_every = 10;
  if (!modal) {
    sc.target = [] { return std::make_unique<Owned<coupling::SpringMass>>(3, 0.1, 30.0); };
    return sc;
  }
  sc.target = [] {
    const coupling::InterfaceMesh face({-8.0, -4.0, 0.0, 4.0, 8.0}, {-8.0, -4.0, 0.0, 4.0, 8.0});
    const std::size_t n = face.size();
    std::vector<double> flat(n, 1.0 / std::sqrt(30.0)), tilted(n);
    for (std::size_t i = 0; i < n; ++i)
      tilted[i] = flat[i] * (i % 2 ? 1.0 : -1.0);
    std::vector<double> g(n * n);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        g[j * n + i] = 1e-2 / (1.0 + std::abs(double(i) - double(j)));
    return std::make_unique<Owned<coupling::ModalPlate>>(
        3, face, std::vector<double>{std::sqrt(0.1 / 30.0), 0.2},
        std::vector<std::vector<double>>{flat, tilted}, g, 30.0);
  };
  return sc;
}

void expect_same(const Outcome& a, const Outcome& b) {
  EXPECT_EQ(a.r.steps, b.r.steps);
  EXPECT_EQ(a.r.stop, b.r.stop);
  EXPECT_EQ(a.r.step_force, b.r.step_force);
  EXPECT_EQ(a.r.window_force, b.r.window_force);
  ASSERT_EQ(a.r.ledger.size(), b.r.ledger.size());
  for (std::size_t k = 0; k < a.r.ledger.size(); ++k)
    EXPECT_EQ(a.r.ledger[k].total(), b.r.ledger[k].total()) << k;
  EXPECT_EQ(a.r.impulse, b.r.impulse);
  EXPECT_EQ(a.r.momentum_change, b.r.momentum_change);
  EXPECT_EQ(a.r.first_contact, b.r.first_contact);
  EXPECT_EQ(a.r.last_contact, b.r.last_contact);
  EXPECT_EQ(a.r.neighbor_rebuilds, b.r.neighbor_rebuilds);
  EXPECT_EQ(a.rings, b.rings);
}

} // namespace

TEST(RunState, ARunRestoredBetweenStepsEndsAsTheUninterruptedOne) {
  // Saved before the contact, at its largest load (contacts opening and closing, the list
  // rebuilt since), and just before the end; lightly and heavily damped; continued on one
  // thread and on two.
  for (double alpha : {0.01, 0.9}) {
    Scene sc;
    sc.alpha = alpha;
    const Outcome whole = run(sc, 0);
    ASSERT_GT(whole.r.first_contact, 0);
    const long contact = static_cast<long>(whole.r.first_contact / 0.1);
    const long peak = std::max_element(whole.r.step_force.begin(), whole.r.step_force.end()) -
                      whole.r.step_force.begin();
    ASSERT_GT(peak, contact);
    for (long at : {contact / 2, peak, whole.r.steps - 1}) {
      SCOPED_TRACE("alpha " + std::to_string(alpha) + ", saved after step " + std::to_string(at));
      expect_same(whole, run(sc, at));
      expect_same(whole, run(sc, at, 2));
    }
  }
}

TEST(RunState, ARunOnADeformableTargetRestoredBetweenStepsEndsAsTheUninterruptedOne) {
  // The body's state and the exchange's (the predictor, the impulse gathered since the body's
  // last step: saved between two of its steps as well as at one) go with the bag's.
  for (bool modal : {false, true}) {
    const Scene sc = on_a_body(modal);
    const Outcome whole = run(sc, 0);
    ASSERT_GT(whole.r.first_contact, 0);
    double moved = 0;
    for (const auto& l : whole.r.ledger)
      moved = std::max(moved, l.target_kinetic + l.target_strain);
    ASSERT_GT(moved, 1e-3 * whole.r.incident_energy) << "the target took no part";
    // Around the largest load (a body step every 3 DEM steps: one save at a step of the body,
    // two between).
    const long peak = std::max_element(whole.r.step_force.begin(), whole.r.step_force.end()) -
                      whole.r.step_force.begin();
    for (long at : {peak, peak + 1, peak + 2}) {
      SCOPED_TRACE(std::string(modal ? "modal plate" : "spring mass") + ", saved after step " +
                   std::to_string(at));
      expect_same(whole, run(sc, at));
    }
  }
}

TEST(RunState, AStateOfAnotherRunOrOfAnotherKindIsRefused) {
  coupling::ImpactParameters p;
  dem::DemSystem s = test::carved_bag(5.0, 0.01);
  coupling::RigidPlane plane;
  coupling::ImpactRun run(s, plane, p, 5.0);
  std::string state;
  run.set_between_steps([&](long n) {
    if (n == 100) {
      dem::StateWriter w;
      run.save_state(w);
      state = w.bytes();
      throw Interrupted{};
    }
  });
  EXPECT_THROW(run.run(), Interrupted);
  // Another step: the run would not continue the saved one.
  p.dt = 0.05;
  dem::DemSystem t = test::carved_bag(5.0, 0.01);
  coupling::ImpactRun other(t, plane, p, 5.0);
  dem::StateReader r(state);
  EXPECT_THROW(other.restore_state(r), dem::StateError);
  // A map where the saved run had none.
  coupling::ImpactRun with_map(t, plane, coupling::ImpactParameters{}, 5.0);
  coupling::LoadMap map(small_map(), p.window, 0.1);
  with_map.set_load_map(&map);
  dem::StateReader again(state);
  EXPECT_THROW(with_map.restore_state(again), dem::StateError);
  // A target that keeps no account of its state refuses to save one.
  struct Unsaved final : coupling::Target {
    std::string name() const override { return "unsaved"; }
    void add_contact_forces(dem::ParticleSet&, dem::StepContext, const dem::ContactModel&,
                            coupling::TargetStep& out) override {
      out = {};
    }
  } unsaved;
  dem::DemSystem u = test::carved_bag(5.0, 0.01);
  coupling::ImpactRun lost(u, unsaved, coupling::ImpactParameters{}, 5.0);
  EXPECT_FALSE(lost.can_checkpoint());
  dem::StateWriter w;
  EXPECT_THROW(lost.save_state(w), std::invalid_argument);
}
