#include "dem/impactor_builder.h"

#include "dem/contact_law.h"
#include "dem/contact_search.h"
#include "dem/random.h"
#include "dem/system.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace softimpact::dem {

double max_grain_radius(const GrainParameters& g) {
  return 1.0 + g.radius_truncation * g.radius_spread;
}

static double draw_radius(const GrainParameters& g, Random& rng) {
  if (g.radius_spread <= 0)
    return 1.0;
  for (;;) {
    const double u = rng.normal();
    if (std::abs(u) <= g.radius_truncation)
      return 1.0 + g.radius_spread * u;
  }
}

ParticleSet grid_of_grains(const GrainParameters& g, int n, double* side) {
  if (n < 1)
    throw std::invalid_argument("grid_of_grains: grains per side must be at least 1");
  if (g.radius_spread < 0 || g.radius_truncation <= 0 || g.radius_spread * g.radius_truncation >= 1)
    throw std::invalid_argument("grid_of_grains: the radius law must keep radii positive");
  Random rng(g.seed);
  // 2 % more than the largest possible diameter: no two grains touch on the grid.
  const double a = 2.0 * max_grain_radius(g) * 1.02;
  ParticleSet p;
  p.reserve(static_cast<std::size_t>(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double r = draw_radius(g, rng);
        p.add((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a, r, g.density_mass * r * r * r,
              g.stiffness);
      }
  // Small random velocities break the grid's symmetry; the drag of the compaction removes them.
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] = rng.uniform(-1e-3, 1e-3);
    p.vy[i] = rng.uniform(-1e-3, 1e-3);
    p.vz[i] = rng.uniform(-1e-3, 1e-3);
  }
  if (side)
    *side = n * a;
  return p;
}

namespace {
// A random close packing of the bag's grains, near the compacted cube's core.
constexpr double packing_fraction = 0.62;
} // namespace

int grains_per_side_for(double radius, double e, double margin) {
  const double spacing = std::cbrt(4.0 / 3.0 * M_PI / packing_fraction);
  return static_cast<int>(std::ceil(2.0 * (radius + e + margin) / spacing)) + 1;
}

double largest_cube_side(int n) {
  // Measured (2026-12-24, seed 2009, spread 0.1): sides of 1.06, 1.04, 1.02 and 1.02 times
  // n x spacing at n = 6, 9, 14, 20 (looser layers along the walls); the widest spread (0.3)
  // adds at most cbrt(1 + 3 x 0.3^2) = 1.08 to the volume's side. 1.3 bounds both.
  const double spacing = std::cbrt(4.0 / 3.0 * M_PI / packing_fraction);
  return 1.3 * n * spacing;
}

double expected_grains(double r) {
  return packing_fraction * r * r * r; // (4/3 pi r^3) phi / (4/3 pi 1^3)
}

namespace {

std::array<PlaneWall, 6> box_walls(double side) {
  return {PlaneWall{1, 0, 0, 0},      PlaneWall{-1, 0, 0, -side}, PlaneWall{0, 1, 0, 0},
          PlaneWall{0, -1, 0, -side}, PlaneWall{0, 0, 1, 0},      PlaneWall{0, 0, -1, -side}};
}

// Solid fraction from the grains whose centres lie in a central sphere: unbiased for a
// homogeneous packing and blind to the looser layers along the walls.
double core_solid_fraction(const ParticleSet& p, double side, double core_radius) {
  const double c = 0.5 * side;
  double volume = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = p.x[i] - c, dy = p.y[i] - c, dz = p.z[i] - c;
    if (dx * dx + dy * dy + dz * dz < core_radius * core_radius)
      volume += p.radius[i] * p.radius[i] * p.radius[i];
  }
  return volume / (core_radius * core_radius * core_radius);
}

} // namespace

CompactedCube compact(const GrainParameters& g, const CompactionParameters& c,
                      const std::function<void(long, double)>& progress) {
  if (c.target_overlap <= 0 || c.dt <= 0 || c.max_steps <= 0 || c.max_growth_rate <= 0)
    throw std::invalid_argument("compact: target overlap, dt, growth rate and steps must be > 0");
  double side0 = 0;
  DemSystem sys;
  sys.particles = grid_of_grains(g, c.grains_per_side, &side0);
  sys.model.alpha = c.alpha;
  sys.model.min_force = 0; // no cohesion while packing
  sys.set_threads(c.threads);
  ParticleSet& p = sys.particles;
  const std::size_t n = p.size();
  const std::vector<double> r0 = p.radius;
  const double rmax0 = *std::max_element(r0.begin(), r0.end());
  const auto walls = box_walls(side0);

  auto external_forces = [&](ForceTally& t) {
    const StepContext v = sys.step_context();
    for (const PlaneWall& w : walls)
      t += add_wall_forces(p, v, w, sys.model);
    for (std::size_t i = 0; i < n; ++i) {
      const double dm = c.drag * p.mass[i];
      p.fx[i] -= dm * v.x[i];
      p.fy[i] -= dm * v.y[i];
      p.fz[i] -= dm * v.z[i];
    }
  };

  // The default step is stable for the paper's K = 1 (critical near 0.34); a contact's
  // critical step shrinks as 1 / sqrt(K).
  const double kmax = *std::max_element(p.stiffness.begin(), p.stiffness.end());
  const double dt = c.dt / std::sqrt(std::max(1.0, kmax));
  double scale = 1.0;
  ForceTally t = sys.initialise_forces();
  external_forces(t);
  CompactedCube out;
  long step = 0;
  for (; step < c.max_steps; ++step) {
    // Feedback on the growth: grow while the packing is looser than the target overlap,
    // shrink when it is denser, and slow down as it gets close.
    const double mean = t.overlap_sum / static_cast<double>(std::max<std::size_t>(t.active, n));
    const double rate = c.max_growth_rate * std::clamp(1.0 - mean / c.target_overlap, -1.0, 1.0);
    const double next = scale * (1.0 + rate * dt);
    if (next > scale)
      sys.neighbors.add_radius_growth(rmax0 * (next - scale));
    scale = next;
    for (std::size_t i = 0; i < n; ++i)
      p.radius[i] = r0[i] * scale;

    t = sys.step(dt, external_forces);

    if (step % 500 == 499) {
      const double per_contact = t.active ? t.overlap_sum / t.active : 0.0;
      const bool jammed = t.active >= 2 * n;
      const bool at_target = std::abs(per_contact / c.target_overlap - 1.0) < 0.05;
      const bool at_rest = kinetic_energy(p) < 0.02 * t.elastic_energy;
      if (progress)
        progress(step + 1, static_cast<double>(step + 1) / c.max_steps);
      if (jammed && at_target && at_rest) {
        out.report.converged = true;
        ++step;
        break;
      }
    }
  }

  // Scale the packing back so that every grain has its drawn radius (and mass).
  const double inv = 1.0 / scale;
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] *= inv;
    p.y[i] *= inv;
    p.z[i] *= inv;
    p.radius[i] = r0[i];
    p.vx[i] = p.vy[i] = p.vz[i] = 0;
    p.fx[i] = p.fy[i] = p.fz[i] = 0;
  }
  out.side = side0 * inv;
  CompactionReport& rep = out.report;
  rep.steps = step;
  rep.box_side = out.side;
  rep.growth = scale;
  rep.contacts_per_grain = 2.0 * static_cast<double>(t.active) / n; // includes walls
  rep.mean_overlap = t.active ? t.overlap_sum / t.active * inv : 0.0;
  double vol = 0;
  for (double r : r0)
    vol += r * r * r;
  rep.solid_fraction = 4.0 / 3.0 * M_PI * vol / (out.side * out.side * out.side);
  rep.core_solid_fraction = core_solid_fraction(p, out.side, std::max(1.0, 0.5 * out.side - 4.0));
  out.grains = std::move(p);
  return out;
}

namespace {

// Interleaves the bits of two 21-bit integers.
std::uint64_t morton2(std::uint64_t a, std::uint64_t b) {
  auto spread = [](std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 16) & 0x0000ffff0000ffffULL;
    v = (v | v << 8) & 0x00ff00ff00ff00ffULL;
    v = (v | v << 4) & 0x0f0f0f0f0f0f0f0fULL;
    v = (v | v << 2) & 0x3333333333333333ULL;
    v = (v | v << 1) & 0x5555555555555555ULL;
    return v;
  };
  return spread(a) | spread(b) << 1;
}

// Where a grain goes in memory: horizontal slabs one diameter thick, from the bottom up, and
// a Morton curve in (x, y) within each slab. Neighbours then sit close in memory, as along a
// 3-D curve, and the grains beyond any cut in this order that touch grains before it are a
// short run of the slabs after it. Threads split the bag at such cuts (system.h): a run
// costs one transfer of whole cache lines per step, where a 3-D curve scatters the same
// grains over nearly every line of the other thread's half. Slabs across the impact axis
// also keep the grains that touch the target in the first thread's share, the one that
// runs the target's contacts.
std::uint64_t slab_order(double x, double y, double z) {
  auto cell = [](double u) { return static_cast<std::uint64_t>(0.5 * u); };
  return cell(z) << 42 | morton2(cell(x), cell(y));
}

} // namespace

Impactor carve(const CompactedCube& cube, const CarveParameters& cp) {
  if (cp.radius <= 0 || cp.shell_half_width < 0 || cp.joint_tolerance < 0)
    throw std::invalid_argument("carve: radius must be > 0, shell half-width and tolerance >= 0");
  const ParticleSet& g = cube.grains;
  const double c = 0.5 * cube.side;
  const double outer = cp.radius + cp.shell_half_width;
  const double inner = cp.radius - cp.shell_half_width;
  if (outer > c)
    throw std::invalid_argument("carve: R + e = " + std::to_string(outer) +
                                " does not fit in the compacted cube of half-side " +
                                std::to_string(c));
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double dx = g.x[i] - c, dy = g.y[i] - c, dz = g.z[i] - c;
    if (outer - std::sqrt(dx * dx + dy * dy + dz * dz) > 0)
      kept.push_back(i);
  }
  // Memory order on a grid of one diameter, from the corner of the carved ball.
  std::vector<std::uint64_t> code(g.size());
  for (std::size_t i : kept)
    code[i] = slab_order(g.x[i] - c + outer, g.y[i] - c + outer, g.z[i] - c + outer);
  std::stable_sort(kept.begin(), kept.end(),
                   [&](std::size_t a, std::size_t b) { return code[a] < code[b]; });

  Impactor imp;
  ParticleSet& p = imp.particles;
  p.reserve(kept.size());
  std::vector<bool> in_shell;
  in_shell.reserve(kept.size());
  for (std::size_t i : kept) {
    p.add(g.x[i] - c, g.y[i] - c, g.z[i] - c, g.radius[i], g.mass[i], g.stiffness[i]);
    const double d =
        std::sqrt(p.x.back() * p.x.back() + p.y.back() * p.y.back() + p.z.back() * p.z.back());
    in_shell.push_back(d >= inner && d <= outer);
  }
  // Touching pairs: the neighbour list with the tolerance as its skin finds every pair closer
  // than r_i + r_j + tolerance.
  NeighborList nl(cp.joint_tolerance);
  nl.update(p, true);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!in_shell[i])
      continue;
    for (std::uint32_t s = nl.offsets()[i]; s < nl.offsets()[i + 1]; ++s) {
      const std::uint32_t j = nl.neighbors()[s];
      if (!in_shell[j])
        continue;
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
      const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (d < p.radius[i] + p.radius[j] + cp.joint_tolerance) {
        imp.joints.add(static_cast<std::uint32_t>(i), j, d,
                       series_stiffness(p.stiffness[i], p.stiffness[j]));
        p.envelope[i] = p.envelope[j] = 1;
      }
    }
  }
  imp.envelope_count =
      static_cast<std::size_t>(std::count(p.envelope.begin(), p.envelope.end(), 1));
  return imp;
}

} // namespace softimpact::dem
