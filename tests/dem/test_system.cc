// Contact search against brute force, and the conservation laws of the explicit step.
#include "dem/contact_search.h"
#include "dem/random.h"
#include "dem/stability.h"
#include "dem/system.h"
#include "dem/thread_team.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>
#include <utility>

using namespace softimpact::dem;

namespace {

// A loose random gas of grains in a box, with random velocities.
DemSystem random_gas(int n, double box, double speed, std::uint64_t seed) {
  DemSystem s;
  Random rng(seed);
  while (static_cast<int>(s.particles.size()) < n) {
    const double r = rng.uniform(0.8, 1.2);
    const double x = rng.uniform(0, box), y = rng.uniform(0, box), z = rng.uniform(0, box);
    bool free = true;
    for (std::size_t j = 0; j < s.particles.size() && free; ++j) {
      const double dx = x - s.particles.x[j], dy = y - s.particles.y[j], dz = z - s.particles.z[j];
      free = dx * dx + dy * dy + dz * dz > std::pow(r + s.particles.radius[j], 2);
    }
    if (!free)
      continue;
    const std::size_t i = s.particles.add(x, y, z, r, r * r * r, 1.0);
    s.particles.vx[i] = rng.uniform(-speed, speed);
    s.particles.vy[i] = rng.uniform(-speed, speed);
    s.particles.vz[i] = rng.uniform(-speed, speed);
  }
  return s;
}

} // namespace

TEST(NeighborList, FindsExactlyThePairsWithinTheCutoff) {
  DemSystem s = random_gas(400, 18, 0.0, 7);
  // Both scans of the build: 16 candidates at a time (where the processor can) and one at a
  // time.
  for (bool vector_scan : {true, false}) {
    SCOPED_TRACE(vector_scan ? "vector scan" : "scalar scan");
    NeighborList nl(0.4);
    nl.set_vector_scan(vector_scan);
    nl.update(s.particles, true);
    std::set<std::pair<std::uint32_t, std::uint32_t>> listed, expected;
    for (std::uint32_t i = 0; i < s.particles.size(); ++i)
      for (std::uint32_t k = nl.offsets()[i]; k < nl.offsets()[i + 1]; ++k) {
        const std::uint32_t j = nl.neighbors()[k];
        EXPECT_LT(i, j); // half list
        if (k > nl.offsets()[i]) {
          EXPECT_LT(nl.neighbors()[k - 1], j); // rows sorted
        }
        listed.insert({i, j});
      }
    const auto& p = s.particles;
    for (std::uint32_t i = 0; i < p.size(); ++i)
      for (std::uint32_t j = i + 1; j < p.size(); ++j) {
        const double d = std::sqrt(std::pow(p.x[i] - p.x[j], 2) + std::pow(p.y[i] - p.y[j], 2) +
                                   std::pow(p.z[i] - p.z[j], 2));
        if (d < p.radius[i] + p.radius[j] + 0.4)
          expected.insert({i, j});
      }
    EXPECT_EQ(listed, expected);
    EXPECT_GT(expected.size(), 100u);
  }
}

TEST(NeighborList, RebuildsBeforeAContactCanBeMissed) {
  // A far-flung grain stretches the bounding box: the grid must stay small and exact.
  DemSystem s = random_gas(200, 14, 0.0, 3);
  s.particles.add(1e6, 0, 0, 1.0, 1.0, 1.0);
  NeighborList nl(0.3);
  nl.update(s.particles, true);
  EXPECT_FALSE(nl.needs_rebuild(s.particles));
  s.particles.x[5] += 0.16; // 2 x 0.16 > skin
  EXPECT_TRUE(nl.needs_rebuild(s.particles));
  EXPECT_LT(nl.memory_bytes(), 200000u);
}

TEST(Conservation, MomentumOfAFreeCollidingGas) {
  DemSystem s = random_gas(300, 20, 0.05, 11);
  s.model.alpha = 0.3;
  s.initialise_forces();
  const Vec3 q0 = momentum(s.particles);
  double scale = 0;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    scale += s.particles.mass[i] * 0.05;
  std::size_t contacts = 0;
  for (int n = 0; n < 3000; ++n) {
    s.begin_step(0.1);
    contacts += s.compute_internal_forces().active;
    s.end_step(0.1);
  }
  const Vec3 q = momentum(s.particles);
  EXPECT_GT(contacts, 1000u); // there were collisions to test
  EXPECT_NEAR(q.x, q0.x, 1e-12 * scale);
  EXPECT_NEAR(q.y, q0.y, 1e-12 * scale);
  EXPECT_NEAR(q.z, q0.z, 1e-12 * scale);
}

TEST(NeighborList, TwoThreadsBuildTheSameList) {
  DemSystem s = random_gas(600, 22, 0.0, 13);
  NeighborList one(0.3), two(0.3);
  two.set_threads(2, 0);
  one.update(s.particles, true);
  two.update(s.particles, true);
  EXPECT_EQ(one.offsets(), two.offsets());
  EXPECT_EQ(one.neighbors(), two.neighbors());
  EXPECT_GT(one.pair_count(), 200u); // a dense gas: the comparison is not empty
}

TEST(NeighborList, ATeamBuildsTheSameList) {
  // The team path: one chunk per member, built and placed by it (the systems' path); two and
  // three members against one thread, and a second build that reuses the first's storage.
  DemSystem s = random_gas(600, 22, 0.0, 13);
  NeighborList one(0.3);
  one.update(s.particles, true);
  for (int members : {2, 3}) {
    ThreadTeam team(members);
    NeighborList shared(0.3);
    shared.set_threads(members, 0);
    shared.set_team(&team);
    for (int build = 0; build < 2; ++build) {
      shared.update(s.particles, true);
      EXPECT_EQ(one.offsets(), shared.offsets()) << members << " members, build " << build;
      EXPECT_EQ(one.neighbors(), shared.neighbors()) << members << " members, build " << build;
    }
    // A copy does not keep the team (it may outlive it) and still builds the same list.
    NeighborList copy = shared;
    copy.update(s.particles, true);
    EXPECT_EQ(one.neighbors(), copy.neighbors());
  }
  EXPECT_GT(one.pair_count(), 200u);
}

TEST(DemSystem, CopiesMovesAndThreadChangesKeepTheBits) {
  // A system on threads, copied or moved in the middle of a run (each copy gets a team of its
  // own), and its thread count changed (3 members on these 2 cores; 5, more than its blocks):
  // every step's forces must be those of one thread, bit for bit.
  auto start = [] {
    DemSystem s = random_gas(500, 20, 0.05, 17);
    for (double& r : s.particles.radius)
      r *= 1.15; // many contacts
    s.parallel_threshold = 0;
    s.grains_per_block = 40; // 12 blocks
    return s;
  };
  auto step = [](DemSystem& s) {
    s.begin_step(0.05);
    s.compute_internal_forces();
    s.end_step(0.05);
  };
  DemSystem reference = start();
  reference.initialise_forces();
  DemSystem threaded = start();
  threaded.set_threads(2);
  threaded.initialise_forces();
  auto same = [](const DemSystem& a, const DemSystem& b) {
    return a.particles.fx == b.particles.fx && a.particles.fy == b.particles.fy &&
           a.particles.fz == b.particles.fz && a.particles.vx == b.particles.vx;
  };
  ASSERT_TRUE(same(reference, threaded));
  for (int k = 0; k < 200; ++k) {
    if (k == 40) {
      DemSystem copy = threaded; // copied with its team running
      threaded = copy;           // and back: assignment keeps no borrowed team
    }
    if (k == 80) {
      DemSystem moved = std::move(threaded);
      moved.set_threads(3);
      threaded = std::move(moved);
    }
    if (k == 120)
      threaded.set_threads(5);
    if (k == 160)
      threaded.set_threads(1);
    step(reference);
    step(threaded);
    ASSERT_TRUE(same(reference, threaded)) << "step " << k;
  }
  EXPECT_GT(reference.last_contacts().active, 50u);
  EXPECT_GT(reference.neighbors.rebuild_count(), 1u); // the builds were shared too
}

TEST(NeighborList, VectorAndScalarScansBuildTheSameList) {
  // A skin of 0.6 gives ranges of about 9 candidates (one partial vector of 16), one of 3
  // gives about 50 (full vectors and a partial one); grains on the grid's edges too.
  DemSystem s = random_gas(900, 20, 0.0, 29);
  for (double skin : {0.6, 3.0}) {
    SCOPED_TRACE("skin " + std::to_string(skin));
    NeighborList vector_scan(skin), scalar_scan(skin);
    scalar_scan.set_vector_scan(false);
    vector_scan.update(s.particles, true);
    scalar_scan.update(s.particles, true);
    EXPECT_EQ(vector_scan.offsets(), scalar_scan.offsets());
    EXPECT_EQ(vector_scan.neighbors(), scalar_scan.neighbors());
    // Both against the definition: every pair closer than r_i + r_j + skin, once.
    std::size_t expected = 0;
    const auto& p = s.particles;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j)
        expected += std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]) <
                    p.radius[i] + p.radius[j] + skin;
    EXPECT_EQ(vector_scan.pair_count(), expected);
    EXPECT_GT(expected, 1000u);
  }
}

TEST(DemSystem, VectorAndScalarPairFiltersGiveTheSameBits) {
  // The filter picks the listed pairs that touch or may have touched within the step; both
  // versions must pick the same ones, in the same order: then every force has the same bits.
  // Three layouts: one block; rows longer than the whole pair buffer (a skin of 12); many
  // blocks, so that blocks start inside the grains.
  if (!vector_filter_available())
    GTEST_SKIP() << "this processor runs the scalar filter only";
  struct Layout {
    const char* name;
    double skin;
    std::size_t grains_per_block;
    int steps;
  };
  for (const Layout& layout :
       {Layout{"one block", 0.5, 512, 300}, Layout{"long rows", 12.0, 512, 40},
        Layout{"blocks of 64", 0.5, 64, 300}}) {
    SCOPED_TRACE(layout.name);
    DemSystem vector_filter = random_gas(700, 18, 0.08, 31);
    for (double& r : vector_filter.particles.radius)
      r *= 1.1; // grown in place: overlaps from the start, and rows of many partners
    vector_filter.neighbors.set_skin(layout.skin);
    vector_filter.grains_per_block = layout.grains_per_block;
    DemSystem scalar_filter = vector_filter;
    scalar_filter.vector_filter = false;
    std::size_t contacts = 0, events = 0;
    for (DemSystem* s : {&vector_filter, &scalar_filter})
      s->initialise_forces();
    if (layout.skin > 1) {
      std::uint32_t longest = 0;
      const auto& off = vector_filter.neighbors.offsets();
      for (std::size_t i = 0; i + 1 < off.size(); ++i)
        longest = std::max(longest, off[i + 1] - off[i]);
      EXPECT_GT(longest, 256u); // longer than the buffer of close pairs
    }
    for (int n = 0; n < layout.steps; ++n) {
      for (DemSystem* s : {&vector_filter, &scalar_filter})
        s->begin_step(0.1);
      contacts += vector_filter.compute_internal_forces().active;
      scalar_filter.compute_internal_forces();
      events += vector_filter.events().impulses.size();
      ASSERT_EQ(vector_filter.events().impulses.size(), scalar_filter.events().impulses.size());
      for (DemSystem* s : {&vector_filter, &scalar_filter})
        s->end_step(0.1);
    }
    EXPECT_GT(contacts, 1000u); // there were contacts to filter
    EXPECT_GT(events, 0u);      // and contacts that opened or closed inside a step
    EXPECT_EQ(vector_filter.particles.x, scalar_filter.particles.x);
    EXPECT_EQ(vector_filter.particles.vz, scalar_filter.particles.vz);
    EXPECT_EQ(vector_filter.particles.fy, scalar_filter.particles.fy);
  }
}

TEST(DemSystem, FilterInTheBagsFrameGivesTheForcesAndEventsOfNoFilter) {
  // The system's own filter (reaches counted relative to the mean velocity of the grains)
  // against the pass without a filter, at every step, for gases moving as a whole at 0,
  // 0.3 and 3 (relative velocities 0.05). One block, so both sum in the same order: the same
  // bits, and the same impulse corrections one by one.
  for (double bulk : {0.0, 0.3, 3.0}) {
    SCOPED_TRACE("bulk velocity " + std::to_string(bulk));
    DemSystem s = random_gas(500, 16, 0.05, 41);
    for (double& r : s.particles.radius)
      r *= 1.1;
    for (double& vz : s.particles.vz)
      vz += bulk;
    s.initialise_forces();
    const std::size_t n = s.particles.size();
    std::size_t events = 0;
    for (int step = 0; step < 60; ++step) {
      s.begin_step(0.1);
      StepContext v = s.step_context(); // no filter: reaches from the largest speed
      EventCorrections expected_events;
      v.events = &expected_events;
      std::vector<double> f(3 * n, 0.0);
      const ForceTally expected =
          add_pair_forces(s.particles, v, s.neighbors, s.model, 0, n,
                          ForceArrays{f.data(), f.data() + n, f.data() + 2 * n});
      const ForceTally got = s.compute_internal_forces();
      ASSERT_EQ(std::vector<double>(f.begin(), f.begin() + n), s.particles.fx) << "step " << step;
      ASSERT_EQ(std::vector<double>(f.begin() + 2 * n, f.end()), s.particles.fz) << "step " << step;
      EXPECT_EQ(got.active, expected.active);
      EXPECT_EQ(got.elastic_energy, expected.elastic_energy);
      const auto& a = s.events().impulses;
      const auto& b = expected_events.impulses;
      ASSERT_EQ(a.size(), b.size()) << "step " << step;
      for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k].i, b[k].i);
        EXPECT_EQ(a[k].j, b[k].j);
        EXPECT_EQ(a[k].jx, b[k].jx);
        EXPECT_EQ(a[k].jz, b[k].jz);
      }
      EXPECT_EQ(s.events().dissipated_energy, expected_events.dissipated_energy);
      events += a.size();
      s.end_step(0.1);
    }
    EXPECT_GT(events, 20u); // contacts opened and closed inside steps
  }
}

TEST(PairFilter, AnyFrameSelectsEveryPairThatCarriesAForceOrAnEvent) {
  // A gas that moves as a whole (0.3 along x) with relative velocities of 0.05: the filter's
  // reaches r_i + |v_i - u| dt must pass every pair that touches or may have touched within
  // the step, whatever the frame velocity u. Reference: the pass without a filter (double
  // precision, reaches from the largest speed).
  DemSystem s = random_gas(600, 18, 0.05, 37);
  for (double& r : s.particles.radius)
    r *= 1.1; // overlaps, and pairs that open and close within a step
  for (double& vx : s.particles.vx)
    vx += 0.3;
  s.initialise_forces();
  for (int n = 0; n < 20; ++n) {
    s.begin_step(0.5);
    s.compute_internal_forces();
    s.end_step(0.5);
  }
  s.begin_step(0.5);
  const ParticleSet& p = s.particles;
  const std::size_t n = p.size();
  auto forces = [&](const double* frame, EventCorrections& events) {
    StepContext v = s.step_context();
    v.events = &events;
    std::vector<FilterPoint> q(n);
    if (frame) {
      double amax = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double w = std::hypot(v.x[i] - frame[0], v.y[i] - frame[1], v.z[i] - frame[2]);
        q[i] = {float(p.x[i]), float(p.y[i]), float(p.z[i]), float(p.radius[i] + v.dt * w)};
        amax = std::max({amax, std::abs(p.x[i]), std::abs(p.y[i]), std::abs(p.z[i])});
      }
      v.filter = q.data();
      v.filter_margin = float(8 * amax * 1.2e-7 + 1e-5);
    }
    std::vector<double> f(3 * n, 0.0);
    const ForceTally t = add_pair_forces(p, v, s.neighbors, s.model, 0, n,
                                         ForceArrays{f.data(), f.data() + n, f.data() + 2 * n});
    return std::make_pair(f, t);
  };
  EventCorrections none;
  const auto reference = forces(nullptr, none);
  ASSERT_GT(reference.second.active, 100u);
  ASSERT_GT(none.impulses.size(), 5u); // contacts that opened or closed inside the step
  const double rest[3] = {0, 0, 0}, bulk[3] = {0.3, 0, 0}, odd[3] = {-0.4, 0.2, 0.1};
  for (const double* frame : {rest, bulk, odd}) {
    SCOPED_TRACE("frame " + std::to_string(frame[0]));
    EventCorrections events;
    const auto filtered = forces(frame, events);
    EXPECT_EQ(filtered.first, reference.first);
    EXPECT_EQ(filtered.second.active, reference.second.active);
    EXPECT_EQ(filtered.second.elastic_energy, reference.second.elastic_energy);
    EXPECT_EQ(events.impulses.size(), none.impulses.size());
  }
}

TEST(DemSystem, ForceBlocksChangeOnlyTheRoundingOfTheForces) {
  // Blocks split the work and add the forces on other blocks' grains afterwards: the same
  // forces as one block, up to the rounding of the sums, and still equal and opposite.
  DemSystem one = random_gas(500, 20, 0.05, 17);
  for (double& r : one.particles.radius)
    r *= 1.15; // grown in place: many overlaps
  DemSystem many = one;
  many.grains_per_block = 40; // 12 blocks
  one.initialise_forces();
  many.initialise_forces();
  ASSERT_GT(one.last_contacts().active, 100u);
  double fx = 0, fy = 0, fz = 0, scale = 0;
  for (std::size_t i = 0; i < one.particles.size(); ++i) {
    scale = std::max(scale, std::abs(one.particles.fx[i]));
    EXPECT_NEAR(many.particles.fx[i], one.particles.fx[i],
                1e-12 * (1 + std::abs(one.particles.fx[i])));
    EXPECT_NEAR(many.particles.fy[i], one.particles.fy[i],
                1e-12 * (1 + std::abs(one.particles.fy[i])));
    EXPECT_NEAR(many.particles.fz[i], one.particles.fz[i],
                1e-12 * (1 + std::abs(one.particles.fz[i])));
    fx += many.particles.fx[i];
    fy += many.particles.fy[i];
    fz += many.particles.fz[i];
  }
  EXPECT_NEAR(fx, 0, 1e-12 * scale * one.particles.size());
  EXPECT_NEAR(fy, 0, 1e-12 * scale * one.particles.size());
  EXPECT_NEAR(fz, 0, 1e-12 * scale * one.particles.size());
}

TEST(DemSystem, JointsGivenOrEditedOutOfOrderPullAsInOnePass) {
  // Each block takes the joints whose lower grain it holds, which needs them ordered; joints
  // given in any order, or edited between evaluations, must still all pull once, as the plain
  // pass over the whole set computes them (up to the rounding of the sums), on 1 and 2
  // threads alike.
  DemSystem base = random_gas(500, 20, 0.0, 23); // no overlaps: joints alone
  Random rng(5);
  JointSet scrambled;
  while (scrambled.size() < 600) {
    const auto a = static_cast<std::uint32_t>(rng.uniform(0, 500));
    const auto b = static_cast<std::uint32_t>(rng.uniform(0, 500));
    const ParticleSet& q = base.particles;
    const double d = std::hypot(q.x[a] - q.x[b], q.y[a] - q.y[b], q.z[a] - q.z[b]);
    if (a != b && d < 6)
      scrambled.add(a, b, 0.9 * d, 2.0); // stretched: every joint pulls
  }
  // The joints as a sorted list of (lower grain, higher grain, rest length, stiffness).
  auto as_ordered_set = [](const JointSet& j) {
    std::vector<std::tuple<std::uint32_t, std::uint32_t, double, double>> v;
    for (std::size_t b = 0; b < j.size(); ++b)
      v.emplace_back(std::min(j.i[b], j.j[b]), std::max(j.i[b], j.j[b]), j.rest_length[b],
                     j.stiffness[b]);
    std::sort(v.begin(), v.end());
    return v;
  };
  auto one_pass = [](ParticleSet q, const JointSet& j) {
    q.zero_forces();
    add_joint_forces(q, j);
    return q;
  };
  auto expect_same_forces = [](const ParticleSet& got, const ParticleSet& want) {
    double scale = 0;
    for (std::size_t i = 0; i < want.size(); ++i)
      scale = std::max({scale, std::abs(want.fx[i]), std::abs(want.fy[i]), std::abs(want.fz[i])});
    ASSERT_GT(scale, 0.1);
    for (std::size_t i = 0; i < want.size(); ++i) {
      ASSERT_NEAR(got.fx[i], want.fx[i], 1e-12 * scale) << "grain " << i;
      ASSERT_NEAR(got.fy[i], want.fy[i], 1e-12 * scale) << "grain " << i;
      ASSERT_NEAR(got.fz[i], want.fz[i], 1e-12 * scale) << "grain " << i;
    }
  };
  for (int threads : {1, 2}) {
    DemSystem s = base;
    s.joints = scrambled;
    s.parallel_threshold = 0;
    s.grains_per_block = 40; // 12 blocks
    s.set_threads(threads);
    s.initialise_forces();
    ASSERT_EQ(s.last_contacts().active, 0u);
    EXPECT_EQ(s.last_joints().active, scrambled.size()) << threads << " thread(s)";
    expect_same_forces(s.particles, one_pass(base.particles, scrambled));
    // Edited in place after the system ordered them, one edit at a time: the last joint
    // turned round (its lower grains stay in order), the last joint moved first, a joint
    // moved to the system's first grain.
    const JointSet ordered = s.joints;
    for (int edit = 0; edit < 3; ++edit) {
      JointSet edited = ordered;
      const std::size_t last = edited.size() - 1;
      ASSERT_LT(edited.i[last], edited.j[last]);
      if (edit == 0)
        std::swap(edited.i[last], edited.j[last]);
      if (edit == 1) {
        std::rotate(edited.i.begin(), edited.i.end() - 1, edited.i.end());
        std::rotate(edited.j.begin(), edited.j.end() - 1, edited.j.end());
        std::rotate(edited.rest_length.begin(), edited.rest_length.end() - 1,
                    edited.rest_length.end());
        std::rotate(edited.stiffness.begin(), edited.stiffness.end() - 1, edited.stiffness.end());
      }
      if (edit == 2)
        edited.i[300] = 0; // below the lower grains of the joints before it
      s.joints = edited;
      s.compute_internal_forces();
      expect_same_forces(s.particles, one_pass(s.particles, edited));
      // Reordered as documented (blocks own their joints only in that order), and the same
      // joints.
      EXPECT_EQ(as_ordered_set(s.joints), as_ordered_set(edited)) << "edit " << edit;
      for (std::size_t b = 0; b < s.joints.size(); ++b) {
        ASSERT_LE(s.joints.i[b], s.joints.j[b]) << "edit " << edit << ", joint " << b;
        if (b > 0) {
          ASSERT_LE(s.joints.i[b - 1], s.joints.i[b]) << "edit " << edit << ", joint " << b;
        }
      }
    }
  }
}

TEST(Joints, ASlackJointAtZeroLengthPullsWithZero) {
  // Two grains on top of each other, joined with a rest length: slack, so no force at all
  // (and no 0 / 0).
  ParticleSet p;
  p.add(1, 2, 3, 1.0, 1.0, 1.0);
  p.add(1, 2, 3, 1.0, 1.0, 1.0);
  JointSet j;
  j.add(0, 1, 2.0, 1.0);
  const ForceTally t = add_joint_forces(p, j);
  EXPECT_EQ(t.active, 0u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(p.fx[i], 0.0);
    EXPECT_EQ(p.fy[i], 0.0);
    EXPECT_EQ(p.fz[i], 0.0);
  }
}

TEST(WallContacts, SameForcesAsThePassOverAllGrains) {
  // The list of grains near the wall, kept between neighbour builds, must give exactly the
  // contacts and forces of a pass over every grain: two copies of a falling gas, one with
  // each, stay bit-identical over many builds.
  DemSystem a = random_gas(300, 20, 0.05, 23);
  for (std::size_t i = 0; i < a.particles.size(); ++i)
    a.particles.vz[i] -= 0.1; // towards the floor z = 0
  DemSystem b = a;
  const PlaneWall floor{0, 0, 1, 0};
  WallContacts near;
  a.initialise_forces();
  b.initialise_forces();
  std::size_t contacts = 0;
  for (int n = 0; n < 3000; ++n) {
    a.begin_step(0.05);
    b.begin_step(0.05);
    a.compute_internal_forces();
    b.compute_internal_forces();
    std::vector<WallContact> ca, cb;
    add_wall_forces(a.particles, a.step_context(), floor, a.model, &ca);
    near.add_forces(b.particles, b.step_context(), floor, b.model, &cb);
    ASSERT_EQ(ca.size(), cb.size()) << "step " << n;
    for (std::size_t k = 0; k < ca.size(); ++k) {
      ASSERT_EQ(ca[k].particle, cb[k].particle);
      ASSERT_EQ(ca[k].force, cb[k].force);
    }
    contacts += ca.size();
    a.end_step(0.05);
    b.end_step(0.05);
  }
  EXPECT_GT(contacts, 1000u);
  EXPECT_GT(a.neighbors.rebuild_count(), 20u);
  EXPECT_LT(near.size(), a.particles.size() / 2); // the list is shorter than all grains
  for (std::size_t i = 0; i < a.particles.size(); ++i)
    ASSERT_EQ(a.particles.z[i], b.particles.z[i]);
}

TEST(Conservation, EnergyErrorIsBoundedAndDoesNotDriftWithoutDamping) {
  // alpha = 0, no joints: kinetic + contact energy is conserved up to a bounded oscillating
  // error of order (w dt)^2 (docs/oracles.md). A dense gas in a box of six walls keeps colliding.
  DemSystem s = random_gas(250, 17, 0.05, 5);
  s.model.alpha = 0;
  const PlaneWall walls[6] = {{1, 0, 0, 0},    {-1, 0, 0, -17}, {0, 1, 0, 0},
                              {0, -1, 0, -17}, {0, 0, 1, 0},    {0, 0, -1, -17}};
  const double dt = 0.05;
  auto forces = [&] {
    ForceTally t = s.compute_internal_forces();
    for (const auto& w : walls)
      t += add_wall_forces(s.particles, s.step_context(), w, s.model);
    return t.elastic_energy;
  };
  s.initialise_forces();
  double elastic = forces();
  const double e0 = kinetic_energy(s.particles) + elastic;
  const StabilityEstimate est = estimate_critical_time_step(s.particles, s.joints, true);
  const double bound = std::pow(est.omega_max * dt, 2) / 4; // harmonic Verlet error amplitude
  double worst = 0, first = 0, last = 0;
  const int steps = 40000;
  for (int n = 0; n < steps; ++n) {
    s.begin_step(dt);
    elastic = forces();
    s.end_step(dt);
    const double err = (kinetic_energy(s.particles) + elastic - e0) / e0;
    worst = std::max(worst, std::abs(err));
    if (n < steps / 4)
      first += err / (steps / 4);
    if (n >= 3 * steps / 4)
      last += err / (steps / 4);
  }
  EXPECT_LT(worst, bound);
  // No drift: the mean error of the last quarter is no larger than the bound's tenth.
  EXPECT_LT(std::abs(last - first), 0.1 * bound);
}

TEST(NeighborList, ACopyKeepsItsScan) {
  // A list told to scan without vectors stays so when copied or assigned (the copy
  // constructor is written by hand: every member must be in it).
  NeighborList scalar(0.5);
  scalar.set_vector_scan(false);
  const NeighborList copy(scalar);
  EXPECT_FALSE(copy.vector_scan());
  NeighborList assigned(0.5);
  assigned = scalar;
  EXPECT_FALSE(assigned.vector_scan());
  EXPECT_TRUE(NeighborList(0.5).vector_scan()); // the default, for contrast
}

TEST(DemSystem, ARestoredStateContinuesBitForBit) {
  // A dense damped gas, so that contacts open and close (event corrections) and the list is
  // rebuilt along the way: saved after 300 steps and restored into a system that has never
  // stepped, the next 300 steps give the uninterrupted run's bits, and the list the same
  // schedule of builds.
  DemSystem a = random_gas(150, 12, 0.5, 11);
  a.model.alpha = 0.3;
  DemSystem b = a;
  const double dt = 0.05;
  auto step = [&](DemSystem& s) {
    s.begin_step(dt);
    s.compute_internal_forces();
    s.end_step(dt);
  };
  a.initialise_forces();
  for (int n = 0; n < 300; ++n)
    step(a);
  StateWriter w;
  a.save_state(w);
  StateReader r(w.bytes());
  b.restore_state(r);
  EXPECT_TRUE(r.at_end());
  const std::size_t builds = a.neighbors.rebuild_count();
  for (int n = 0; n < 300; ++n) {
    step(a);
    step(b);
    ASSERT_EQ(a.neighbors.rebuild_count(), b.neighbors.rebuild_count()) << "step " << n;
  }
  EXPECT_GT(a.neighbors.rebuild_count(), builds);
  EXPECT_EQ(a.particles.x, b.particles.x);
  EXPECT_EQ(a.particles.vz, b.particles.vz);
  EXPECT_EQ(a.particles.fy, b.particles.fy);
  // A state cut short, or one that is not a DEM system's, is refused by name.
  const std::string cut = w.bytes().substr(0, w.bytes().size() / 2);
  StateReader short_state(cut);
  DemSystem c;
  EXPECT_THROW(c.restore_state(short_state), StateError);
  StateWriter other;
  other.section("impact result");
  StateReader wrong(other.bytes());
  try {
    c.restore_state(wrong);
    FAIL() << "a state of another kind was read";
  } catch (const StateError& e) {
    EXPECT_NE(std::string(e.what()).find("dem system"), std::string::npos) << e.what();
  }
}
