// The bag builder's invariants (paper section 2.1).
#include "dem/contact_search.h"
#include "dem/impactor_builder.h"
#include "dem/io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

using namespace softimpact::dem;

namespace {

const CompactedCube& small_cube() {
  static const CompactedCube cube = [] {
    GrainParameters g;
    CompactionParameters c;
    c.grains_per_side = 9;
    return compact(g, c);
  }();
  return cube;
}

double dist(const ParticleSet& p, std::size_t i, std::size_t j) {
  return std::sqrt(std::pow(p.x[i] - p.x[j], 2) + std::pow(p.y[i] - p.y[j], 2) +
                   std::pow(p.z[i] - p.z[j], 2));
}

} // namespace

TEST(Builder, GridGrainsDoNotTouchAndFollowTheRadiusLaw) {
  GrainParameters g;
  g.radius_spread = 0.1;
  g.radius_truncation = 2.0;
  const ParticleSet p = grid_of_grains(g, 12);
  ASSERT_EQ(p.size(), 12u * 12 * 12);
  NeighborList nl(0.0);
  nl.update(p, true);
  EXPECT_EQ(nl.pair_count(), 0u); // no two grains within r_i + r_j
  double mean = 0, var = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_LE(std::abs(p.radius[i] - 1.0), 0.2 + 1e-15);
    EXPECT_DOUBLE_EQ(p.mass[i], std::pow(p.radius[i], 3));
    mean += p.radius[i] / p.size();
  }
  for (double r : p.radius)
    var += (r - mean) * (r - mean) / (p.size() - 1);
  // Normal law truncated at 2 sigma: mean 1, standard deviation 0.0880 sigma^-1 ... i.e.
  // sigma * sqrt(1 - 2 * 2 phi(2) / (2 Phi(2) - 1)) = 0.1 * 0.8796.
  EXPECT_NEAR(mean, 1.0, 4 * 0.088 / std::sqrt(p.size()));
  EXPECT_NEAR(std::sqrt(var), 0.08796, 0.006);
}

TEST(Builder, SameSeedSameBagOtherSeedOtherBag) {
  GrainParameters g;
  const ParticleSet a = grid_of_grains(g, 5), b = grid_of_grains(g, 5);
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_EQ(a.vx, b.vx);
  g.seed = 99;
  EXPECT_NE(grid_of_grains(g, 5).radius, a.radius);
}

TEST(Builder, CompactionReachesARandomClosePacking) {
  const CompactedCube& c = small_cube();
  EXPECT_TRUE(c.report.converged);
  // Frictionless spheres jam at random close packing, phi about 0.64 (Bernal; O'Hern et al.
  // 2003); a small box with walls sits a little lower overall.
  EXPECT_GT(c.report.core_solid_fraction, 0.60);
  EXPECT_LT(c.report.core_solid_fraction, 0.68);
  // Isostatic frictionless packing: about 6 contacts per grain.
  EXPECT_GT(c.report.contacts_per_grain, 5.0);
  EXPECT_LT(c.report.contacts_per_grain, 7.0);
}

TEST(Builder, CarvingAndEnvelopeFollowThePaper) {
  const CompactedCube& c = small_cube();
  CarveParameters cp;
  cp.radius = 5;
  cp.shell_half_width = 1.5;
  const Impactor imp = carve(c, cp);
  const ParticleSet& p = imp.particles;
  const double h = 0.5 * c.side;
  // Kept: exactly the grains with R + e - d > 0 around the cube centre.
  std::size_t expected = 0;
  for (std::size_t i = 0; i < c.grains.size(); ++i) {
    const double d = std::sqrt(std::pow(c.grains.x[i] - h, 2) + std::pow(c.grains.y[i] - h, 2) +
                               std::pow(c.grains.z[i] - h, 2));
    expected += (6.5 - d > 0);
  }
  EXPECT_EQ(p.size(), expected);
  auto radial = [&](std::size_t i) {
    return std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]);
  };
  std::set<std::pair<std::uint32_t, std::uint32_t>> joints;
  for (std::size_t b = 0; b < imp.joints.size(); ++b) {
    const auto i = imp.joints.i[b], j = imp.joints.j[b];
    joints.insert({std::min(i, j), std::max(i, j)});
    EXPECT_GE(radial(i), 3.5);
    EXPECT_GE(radial(j), 3.5);
    EXPECT_LT(dist(p, i, j), p.radius[i] + p.radius[j]);        // they touch
    EXPECT_DOUBLE_EQ(imp.joints.rest_length[b], dist(p, i, j)); // rest length at creation
    EXPECT_TRUE(p.envelope[i] && p.envelope[j]);
  }
  // Every touching pair in the shell has its joint; no grain is in the envelope without one.
  std::size_t touching = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j)
      if (radial(i) >= 3.5 && radial(j) >= 3.5 && dist(p, i, j) < p.radius[i] + p.radius[j]) {
        ++touching;
        EXPECT_TRUE(joints.count({i, j})) << i << "-" << j;
      }
  EXPECT_EQ(touching, imp.joints.size());
  EXPECT_GT(touching, 50u);
  std::set<std::uint32_t> bound;
  for (auto [i, j] : joints) {
    bound.insert(i);
    bound.insert(j);
  }
  EXPECT_EQ(bound.size(), imp.envelope_count);
}

TEST(Builder, GrainsBeyondACutThatTouchTheGrainsBeforeItComeFirst) {
  // What two threads rely on (system.h): cut the bag's order anywhere, and the grains after
  // the cut that touch one before it must come before any grain from higher up, so that the
  // thread before the cut reads one short run of the other's memory. In horizontal slabs
  // one diameter (2 r_moy) thick, a grain touching one at height z sits below z + 2 r_max,
  // and every grain up to it in the order sits below that plus one slab.
  const Impactor imp = carve(small_cube(), CarveParameters{5.0, 1.5, 0.0});
  const ParticleSet& p = imp.particles;
  const std::size_t n = p.size();
  const double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  for (std::size_t cut = n / 4; cut <= 3 * n / 4; cut += n / 16) {
    double top_before = -1e300;
    for (std::size_t i = 0; i < cut; ++i)
      top_before = std::max(top_before, p.z[i]);
    std::size_t last_touching = cut;
    for (std::size_t j = cut; j < n; ++j)
      for (std::size_t i = 0; i < cut; ++i)
        if (dist(p, i, j) < p.radius[i] + p.radius[j])
          last_touching = j;
    ASSERT_GT(last_touching, cut) << "cut " << cut;
    for (std::size_t j = cut; j <= last_touching; ++j)
      EXPECT_LT(p.z[j], top_before + 2 * rmax + 2.0) << "cut " << cut << ", grain " << j;
  }
}

TEST(Builder, BagRoundTripsThroughCsv) {
  const Impactor imp = carve(small_cube(), CarveParameters{4.0, 1.5, 0.0});
  const std::string dir = ::testing::TempDir();
  write_atomically(dir + "/p.csv", [&](std::ostream& o) { write_particles_csv(o, imp.particles); });
  write_atomically(dir + "/j.csv", [&](std::ostream& o) { write_joints_csv(o, imp.joints); });
  const ParticleSet p = read_particles_csv(dir + "/p.csv");
  const JointSet j = read_joints_csv(dir + "/j.csv", p);
  EXPECT_EQ(p.x, imp.particles.x); // 17 significant digits round-trip exactly
  EXPECT_EQ(p.radius, imp.particles.radius);
  EXPECT_EQ(p.envelope, imp.particles.envelope);
  EXPECT_EQ(j.rest_length, imp.joints.rest_length);
  EXPECT_EQ(j.stiffness, imp.joints.stiffness);
}

TEST(Builder, MalformedCsvNamesTheLine) {
  const std::string path = ::testing::TempDir() + "/bad.csv";
  write_atomically(path, [](std::ostream& o) {
    o << "id,x,y,z,radius,mass,stiffness,envelope\n0,0,0,0,1,1,1,0\n1,0,0,abc,1,1,1,0\n";
  });
  try {
    read_particles_csv(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":3:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'z'"), std::string::npos) << e.what();
  }
  write_atomically(path, [](std::ostream& o) {
    o << "id,x,y,z,radius,mass,stiffness,envelope\n0,0,0,0,-1,1,1,0\n";
  });
  EXPECT_THROW(read_particles_csv(path), InputError);
  EXPECT_THROW(read_particles_csv(path + ".missing"), InputError);
}
