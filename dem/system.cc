#include "dem/system.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <system_error>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace softimpact::dem {

namespace {

// A grain's single-precision copy for the pair filter, from its offset to the filter's origin,
// and the bound on the offsets that sizes the filter's margin.
inline FilterPoint filter_copy(double rx, double ry, double rz, double reach) {
  return {static_cast<float>(rx), static_cast<float>(ry), static_cast<float>(rz),
          static_cast<float>(reach)};
}
inline double offset_bound(double bound, double rx, double ry, double rz) {
  return std::max(bound, std::max(std::abs(rx), std::max(std::abs(ry), std::abs(rz))));
}

} // namespace

void DemSystem::set_threads(int n) {
#ifdef _OPENMP
  threads_ = std::max(1, n);
#else
  (void)n;
  threads_ = 1;
#endif
  neighbors.set_threads(threads_, parallel_threshold);
}

ForceTally DemSystem::initialise_forces() {
  vpx_ = particles.vx;
  vpy_ = particles.vy;
  vpz_ = particles.vz;
  // The filter's origin: the centre of the grains' box (single precision counts from there).
  const ParticleSet& q = particles;
  if (q.size() > 0) {
    const auto [x0, x1] = std::minmax_element(q.x.begin(), q.x.end());
    const auto [y0, y1] = std::minmax_element(q.y.begin(), q.y.end());
    const auto [z0, z1] = std::minmax_element(q.z.begin(), q.z.end());
    origin_[0] = 0.5 * (*x0 + *x1);
    origin_[1] = 0.5 * (*y0 + *y1);
    origin_[2] = 0.5 * (*z0 + *z1);
  }
  filter_.resize(q.size());
  double amax = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double rx = q.x[i] - origin_[0], ry = q.y[i] - origin_[1], rz = q.z[i] - origin_[2];
    amax = offset_bound(amax, rx, ry, rz);
    filter_[i] = filter_copy(rx, ry, rz, q.radius[i]);
  }
  filter_margin_ = filter_margin(amax);
  double sum[3] = {0, 0, 0}; // the frame: nothing from an earlier run
  for (std::size_t i = 0; i < q.size(); ++i) {
    sum[0] += q.vx[i];
    sum[1] += q.vy[i];
    sum[2] += q.vz[i];
  }
  set_frame(sum[0], sum[1], sum[2], q.size());
  moved_ = 0;
  dt_ = 0; // no step has been taken: nothing opened or closed inside one
  events_.clear();
  team();
  neighbors.update(particles, true);
  return compute_internal_forces();
}

namespace {

struct DriftArrays {
  double *x, *y, *z, *vx, *vy, *vz;
  const double *fx, *fy, *fz, *inv_mass, *radius;
  double *vpx, *vpy, *vpz;
  FilterPoint* filter;
  const double *x0, *y0, *z0; // positions at the last neighbour build
  double ox, oy, oz;          // origin of the filter's single-precision positions
  double ux, uy, uz;          // velocity of the frame the filter's reaches are measured in
};

struct DriftMaxima {
  double v2 = 0, d2 = 0, coordinate = 0;
};

// Half kick and drift of grains [begin, end), the dashpot velocity estimate and the filter
// copy; returns the largest squared speed, squared displacement since the last build and
// filter coordinate. Vectorised (maxima are exact in any order; AVX2 where available, the
// same bits).
__attribute__((target_clones("avx2", "default"))) DriftMaxima
drift_grains(const DriftArrays& g, std::size_t begin, std::size_t end, double dt) {
  const double h = 0.5 * dt;
  double* __restrict x = g.x;
  double* __restrict y = g.y;
  double* __restrict z = g.z;
  double* __restrict vx = g.vx;
  double* __restrict vy = g.vy;
  double* __restrict vz = g.vz;
  const double* __restrict fx = g.fx;
  const double* __restrict fy = g.fy;
  const double* __restrict fz = g.fz;
  const double* __restrict inv_mass = g.inv_mass;
  const double* __restrict radius = g.radius;
  double* __restrict vpx = g.vpx;
  double* __restrict vpy = g.vpy;
  double* __restrict vpz = g.vpz;
  FilterPoint* __restrict filter = g.filter;
  const double* __restrict x0 = g.x0;
  const double* __restrict y0 = g.y0;
  const double* __restrict z0 = g.z0;
  double v2m = 0, d2m = 0, am = 0;
  const double ux0 = g.ux, uy0 = g.uy, uz0 = g.uz;
  // In chunks that stay in the first-level cache: the kick and drift, then the filter copy
  // from what was just written (a loop of its own vectorises better).
  constexpr std::size_t chunk = 512;
  double speed2[chunk];
  for (std::size_t c0 = begin; c0 < end; c0 += chunk) {
    const std::size_t c1 = std::min(end, c0 + chunk);
#pragma omp simd reduction(max : v2m, d2m)
    for (std::size_t i = c0; i < c1; ++i) {
      const double a = h * inv_mass[i];
      const double ax = a * fx[i], ay = a * fy[i], az = a * fz[i];
      const double ux = vx[i] + ax, uy = vy[i] + ay, uz = vz[i] + az;
      vx[i] = ux;
      vy[i] = uy;
      vz[i] = uz;
      const double px = x[i] + dt * ux, py = y[i] + dt * uy, pz = z[i] + dt * uz;
      x[i] = px;
      y[i] = py;
      z[i] = pz;
      const double wx = ux + ax, wy = uy + ay, wz = uz + az;
      vpx[i] = wx;
      vpy[i] = wy;
      vpz[i] = wz;
      const double v2 = wx * wx + wy * wy + wz * wz;
      v2m = std::max(v2m, v2);
      // The reach counts the speed relative to the frame: what matters for a pair is the
      // relative velocity of its grains, |w_j - w_i| <= |w_j - u| + |w_i - u| for any u.
      const double qx = wx - ux0, qy = wy - uy0, qz = wz - uz0;
      speed2[i - c0] = qx * qx + qy * qy + qz * qz;
      const double ex = px - x0[i], ey = py - y0[i], ez = pz - z0[i];
      d2m = std::max(d2m, ex * ex + ey * ey + ez * ez);
    }
#pragma omp simd reduction(max : am)
    for (std::size_t i = c0; i < c1; ++i) {
      const double rx = x[i] - g.ox, ry = y[i] - g.oy, rz = z[i] - g.oz;
      am = offset_bound(am, rx, ry, rz);
      filter[i] = filter_copy(rx, ry, rz, radius[i] + dt * std::sqrt(speed2[i - c0]));
    }
  }
  return {v2m, d2m, am};
}

// The closing half kick of grains [begin, end). A function of its own with unaliased
// arrays, so that it vectorises (as a loop over the particle set's vectors it did not: the
// compiler cannot tell them apart); the same operations per grain, the same bits.
__attribute__((target_clones("avx2", "default"))) void
kick_grains(double* __restrict vx, double* __restrict vy, double* __restrict vz,
            const double* __restrict fx, const double* __restrict fy, const double* __restrict fz,
            const double* __restrict inv_mass, std::size_t begin, std::size_t end, double h) {
#pragma omp simd
  for (std::size_t i = begin; i < end; ++i) {
    const double a = h * inv_mass[i];
    vx[i] += a * fx[i];
    vy[i] += a * fy[i];
    vz[i] += a * fz[i];
  }
}

} // namespace

void DemSystem::begin_step(double dt) {
  ParticleSet& p = particles;
  const std::size_t n = p.size();
  vpx_.resize(n);
  vpy_.resize(n);
  vpz_.resize(n);
  filter_.resize(n);
  double v2max = 0, d2max = 0, amax = 0;
  dt_ = dt;
  events_.clear();
  // The largest displacement since the last neighbour build is measured here, in the same
  // pass as the drift, instead of in a pass of its own.
  const bool built = neighbors.built_x().size() == n;
  const double* x0 = neighbors.built_x().data();
  const double* y0 = neighbors.built_y().data();
  const double* z0 = neighbors.built_z().data();
  const DriftArrays arrays{p.x.data(), p.y.data(), p.z.data(), p.vx.data(), p.vy.data(),
                           p.vz.data(), p.fx.data(), p.fy.data(), p.fz.data(), p.inv_mass.data(),
                           p.radius.data(), vpx_.data(), vpy_.data(), vpz_.data(), filter_.data(),
                           // Before the first build there is no reference: any read-only array
                           // stands in (the displacement is then unused).
                           built ? x0 : p.fx.data(), built ? y0 : p.fy.data(),
                           built ? z0 : p.fz.data(), origin_[0], origin_[1], origin_[2], frame_[0],
                           frame_[1], frame_[2]};
  auto drift = [&](std::size_t begin, std::size_t end, double& v2m, double& d2m, double& am) {
    DriftMaxima m = drift_grains(arrays, begin, end, dt);
    v2m = std::max(v2m, m.v2);
    d2m = std::max(d2m, m.d2);
    am = std::max(am, m.coordinate);
  };
  // The next step's frame, from the velocities it starts from: every 16th grain of each block
  // (the blocks of the last force evaluation), summed by the thread that has just drifted the
  // block and added in block order, so that its bits do not depend on the threads either.
  // (A pass of its own, by one thread, would read lines the other has just written.)
  const std::size_t nb =
      block_start_.size() > 1 && block_start_.back() == n ? block_start_.size() - 1 : 0;
  block_velocity_.resize(nb);
  auto sum_block = [&](std::size_t b) {
    block_velocity_[b] = velocity_sum(block_start_[b], block_start_[b + 1]);
  };
  const int threads = active_threads(n);
  bool summed = false;
  if (threads == 1) {
    drift(0, n, v2max, d2max, amax);
  } else {
    // Maxima are exact whatever the order.
    drift_maxima_.assign(std::max(threads_, 1), DriftPart{});
    // The threads' shares are runs of blocks once the blocks have been shared out.
    summed = nb > 0 && block_of_thread_.size() == std::size_t(threads) + 1 &&
             block_of_thread_.back() == static_cast<int>(nb);
    const int members = on_team(threads, [&](int m, int size) {
      for (int t = m; t < threads; t += size) {
        const Range r = thread_range(t, threads, n);
        DriftPart& q = drift_maxima_[m];
        drift(r.begin, r.end, q.v2, q.d2, q.a);
        if (summed)
          for (int b = block_of_thread_[t]; b < block_of_thread_[t + 1]; ++b)
            sum_block(b);
      }
    });
    for (int m = 0; m < members; ++m) {
      v2max = std::max(v2max, drift_maxima_[m].v2);
      d2max = std::max(d2max, drift_maxima_[m].d2);
      amax = std::max(amax, drift_maxima_[m].a);
    }
  }
  if (!summed)
    for (std::size_t b = 0; b < nb; ++b)
      sum_block(b);
  std::array<double, 4> sum = nb > 0 ? std::array<double, 4>{0, 0, 0, 0} : velocity_sum(0, n);
  for (const auto& v : block_velocity_)
    for (int a = 0; a < 4; ++a)
      sum[a] += v[a];
  set_frame(sum[0], sum[1], sum[2], static_cast<std::size_t>(sum[3]));
  max_speed_ = std::sqrt(v2max);
  filter_margin_ = filter_margin(amax);
  neighbors.set_threads(threads_, parallel_threshold);
  team();
  const bool rebuilt =
      built ? neighbors.update_after_move(p, std::sqrt(d2max)) : neighbors.update(p, true);
  moved_ = rebuilt ? 0.0 : std::sqrt(d2max) + neighbors.radius_growth();
}

// Sum of the dashpot velocity estimates of every 16th grain of [begin, end), from begin, and
// how many were summed. The bulk's velocity needs no more, and the pass stays out of the step.
std::array<double, 4> DemSystem::velocity_sum(std::size_t begin, std::size_t end) const {
  double x = 0, y = 0, z = 0, count = 0;
  for (std::size_t i = begin; i < end; i += 16, ++count) {
    x += vpx_[i];
    y += vpy_[i];
    z += vpz_[i];
  }
  return {x, y, z, count};
}

// The frame of the filter's reaches: the mean velocity of the grains, from their sum. Any
// frame is exact (the filter then selects every pair that carries a force or an event); the
// bulk's velocity makes the reaches tightest. A non-finite mean falls back to rest.
void DemSystem::set_frame(double sx, double sy, double sz, std::size_t n) {
  const double sum[3] = {sx, sy, sz};
  for (int a = 0; a < 3; ++a) {
    const double u = n > 0 ? sum[a] / static_cast<double>(n) : 0.0;
    frame_[a] = std::isfinite(u) ? u : 0.0;
  }
}

void DemSystem::order_joints() {
  // Each joint as (lower, higher) grain, sorted by the lower: the joints whose lower grain
  // belongs to a block are then a contiguous range.
  const std::size_t m = joints.size();
  for (std::size_t b = 0; b < m; ++b)
    if (joints.i[b] > joints.j[b])
      std::swap(joints.i[b], joints.j[b]);
  std::vector<std::size_t> order(m);
  for (std::size_t b = 0; b < m; ++b)
    order[b] = b;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return joints.i[a] != joints.i[b] ? joints.i[a] < joints.i[b] : joints.j[a] < joints.j[b];
  });
  JointSet sorted;
  for (std::size_t b : order)
    sorted.add(joints.i[b], joints.j[b], joints.rest_length[b], joints.stiffness[b]);
  joints = std::move(sorted);
}

// Rounding to float moves a coordinate by at most amax 2^-24 and a reach by 2^-24 of it; the
// filter's differences, squares and sums add a few such roundings. Eight times the coordinate
// bound and 1e-5 r_moy cover them with room.
float DemSystem::filter_margin(double amax) {
  return static_cast<float>(8.0 * amax * std::numeric_limits<float>::epsilon() + 1e-5);
}

int DemSystem::force_blocks_for(std::size_t n) const {
  return static_cast<int>(
      std::clamp<std::size_t>(n / std::max<std::size_t>(grains_per_block, 1), 1, max_force_blocks));
}

int DemSystem::active_threads(std::size_t n) const {
  return n >= parallel_threshold ? std::min<int>(threads_, force_blocks_for(n)) : 1;
}

double DemSystem::wall_time() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The team of threads_ members, made on first use, and lent to the neighbour build (two
// teams would compete for the cores); none with one thread, or inside an OpenMP parallel
// region (systems run side by side, each on its caller's thread).
ThreadTeam* DemSystem::team() {
  bool nested = false;
#ifdef _OPENMP
  nested = omp_in_parallel();
#endif
  if (threads_ <= 1 || nested) {
    if (threads_ <= 1)
      team_.team.reset();
    neighbors.set_team(nullptr);
    return nullptr;
  }
  if (!team_.team || team_.team->size() != threads_) {
    team_.team.reset();
    try {
      team_.team = std::make_unique<ThreadTeam>(threads_);
    } catch (const std::system_error&) {
      // No thread to be had (a process limit): go on with one, as OpenMP would.
      threads_ = 1;
      neighbors.set_threads(1, parallel_threshold);
      neighbors.set_team(nullptr);
      return nullptr;
    }
  }
  neighbors.set_team(team_.team.get());
  return team_.team.get();
}

// Members beyond the shares do nothing but take part in the barriers.
int DemSystem::on_team(int threads, const std::function<void(int, int)>& work) {
  ThreadTeam* t = team();
  if (!t || threads <= 1) {
    work(0, 1);
    return 1;
  }
  const int members = t->size();
  t->run([&](int m) { work(m, members); });
  return std::min(members, threads);
}

// The grains of thread t: those of its run of blocks (an even split before the first force
// evaluation).
DemSystem::Range DemSystem::thread_range(int t, int threads, std::size_t n) const {
  if (block_of_thread_.size() == std::size_t(threads) + 1 && block_start_.size() > 1 &&
      block_start_.back() == n)
    return {block_start_[block_of_thread_[t]], block_start_[block_of_thread_[t + 1]]};
  return {n * t / threads, n * (t + 1) / threads};
}

// Orders a block's halo records by the block of their grain (stable: each block's records keep
// their order), as indices, so that each thread finds the records meant for its blocks.
void DemSystem::index_halo_by_block(BlockState& state) const {
  const std::size_t nb = block_start_.size() - 1;
  auto block_of = [&](std::uint32_t grain) { return std::size_t{block_of_grain_[grain]}; };
  state.halo_start.assign(nb + 2, 0);
  for (const HaloForce& h : state.halo)
    ++state.halo_start[block_of(h.grain) + 2];
  for (std::size_t b = 2; b < nb + 2; ++b)
    state.halo_start[b] += state.halo_start[b - 1];
  state.halo_order.resize(state.halo.size());
  for (std::uint32_t k = 0; k < state.halo.size(); ++k)
    state.halo_order[state.halo_start[block_of(state.halo[k].grain) + 1]++] = k;
}

void DemSystem::share_blocks(int threads) {
  const int nb = static_cast<int>(block_start_.size()) - 1;
  if (thread_speed_.size() != std::size_t(threads)) {
    thread_speed_.assign(threads, 1.0);
    thread_seconds_.assign(threads, 0.0);
    thread_work_.assign(threads, 0.0);
    steps_measured_ = 0;
  }
  // Work of a block: its listed pairs plus its grains.
  const auto& off = neighbors.offsets();
  auto work = [&](int b) {
    return double(off[block_start_[b + 1]] - off[block_start_[b]]) +
           double(block_start_[b + 1] - block_start_[b]);
  };
  if (block_of_thread_.size() == std::size_t(threads) + 1 && block_of_thread_.back() == nb) {
    for (int t = 0; t < threads; ++t)
      for (int b = block_of_thread_[t]; b < block_of_thread_[t + 1]; ++b)
        thread_work_[t] += work(b);
    // Every 64 steps, each thread's speed (work per second) from what it did.
    if (++steps_measured_ == 64) {
      for (int t = 0; t < threads; ++t)
        if (thread_seconds_[t] > 0 && thread_work_[t] > 0)
          thread_speed_[t] = 0.5 * thread_speed_[t] + 0.5 * thread_work_[t] / thread_seconds_[t];
      std::fill(thread_seconds_.begin(), thread_seconds_.end(), 0.0);
      std::fill(thread_work_.begin(), thread_work_.end(), 0.0);
      steps_measured_ = 0;
    } else {
      return; // keep the runs between measurements
    }
  }
  // Runs of blocks with work in proportion to the speeds, each thread at least one block.
  double total = 0, speed = 0;
  for (int b = 0; b < nb; ++b)
    total += work(b);
  for (double v : thread_speed_)
    speed += v;
  block_of_thread_.assign(threads + 1, nb);
  block_of_thread_[0] = 0;
  double done = 0, goal = 0;
  int b = 0;
  for (int t = 0; t + 1 < threads; ++t) {
    goal += total * thread_speed_[t] / speed;
    const int first = b;
    while (b < nb - (threads - 1 - t) && (b == first || done + 0.5 * work(b) <= goal))
      done += work(b++);
    block_of_thread_[t + 1] = b;
  }
}

namespace {

// Whether every joint has its lower grain first, in increasing order of that grain: what
// lets each block of grains own a contiguous range of them. Branch-free, so that the
// compiler may vectorise it (it does not vectorise a loop that stops at the first fault).
bool joints_in_order(const JointSet& joints) {
  const std::size_t m = joints.size();
  const std::uint32_t* __restrict ji = joints.i.data();
  const std::uint32_t* __restrict jj = joints.j.data();
  unsigned bad = 0;
#pragma omp simd reduction(| : bad)
  for (std::size_t k = 0; k < m; ++k)
    bad |= ji[k] > jj[k];
#pragma omp simd reduction(| : bad)
  for (std::size_t k = 1; k < m; ++k)
    bad |= ji[k] < ji[k - 1];
  return !bad;
}

} // namespace

void DemSystem::set_blocks() {
  const std::size_t n = particles.size();
  const int nb = force_blocks_for(n);
  const auto& off = neighbors.offsets();
  block_start_.assign(nb + 1, n);
  block_start_[0] = 0;
  for (int b = 1; b < nb; ++b)
    block_start_[b] = static_cast<std::size_t>(
        std::lower_bound(off.begin(), off.end(), off[n] / nb * b) - off.begin());
  if (blocks_.size() != std::size_t(nb))
    blocks_.assign(nb, {});
}

ForceTally DemSystem::compute_internal_forces() {
  ParticleSet& p = particles;
  const std::size_t n = p.size();
  // Checked at every call, in case a caller edited them (one vectorised pass).
  if (!joints_in_order(joints))
    order_joints();
  // Fixed blocks of consecutive grains with about equal numbers of listed pairs fix the order
  // of every sum: the force on a grain of block c is its own block's contributions, then
  // those of blocks c - 1, c - 2, ..., 0, each in row order. A thread runs its blocks from
  // the last down, so it adds the contributions of its own earlier blocks straight into the
  // arrays in that order; those on grains of a later thread's blocks are recorded as halo
  // forces, which that thread adds after all blocks, again from the nearest block down. One
  // thread records nothing. The sums never depend on which thread ran which block.
  set_blocks();
  const int nb = static_cast<int>(blocks_.size());
  StepContext v = step_context();
  if (filter_.size() == n) {
    v.filter = filter_.data();
    v.filter_margin = filter_margin_;
    v.vector_filter = vector_filter;
  }
  const auto first_joint = [&](std::size_t grain) {
    return static_cast<std::size_t>(
        std::lower_bound(joints.i.begin(), joints.i.end(), static_cast<std::uint32_t>(grain)) -
        joints.i.begin());
  };
  // Block b, adding directly into the forces of grains below owned_end.
  auto force_block = [&](int b, std::size_t owned_end) {
    const std::size_t lo = block_start_[b], hi = block_start_[b + 1];
    std::fill(p.fx.begin() + lo, p.fx.begin() + hi, 0.0);
    std::fill(p.fy.begin() + lo, p.fy.begin() + hi, 0.0);
    std::fill(p.fz.begin() + lo, p.fz.begin() + hi, 0.0);
    BlockState& state = blocks_[b];
    state.halo.clear();
    state.events.clear();
    const ForceArrays out{p.fx.data(), p.fy.data(), p.fz.data(), owned_end, &state.halo};
    StepContext vb = v;
    vb.events = v.events ? &state.events : nullptr;
    state.contacts = add_pair_forces(p, vb, neighbors, model, lo, hi, out);
    state.joints = add_joint_forces(p, joints, first_joint(lo), first_joint(hi), out);
  };
  const int threads = active_threads(n);
  threads_used_ = 1;
  if (threads == 1) {
    for (int b = nb - 1; b >= 0; --b)
      force_block(b, n);
  } else {
    // Each thread takes a contiguous run of blocks, the same grains as in the drift and kick
    // loops, so that the data stays in its core's caches; runs are resized from the measured
    // speed of each thread (unequal cores), which moves work, never changes a sum.
    share_blocks(threads);
    index_grains_by_block();
    // A team smaller than asked for (one, inside an OpenMP parallel region) has each member
    // take the shares of the missing ones, so every block is still done.
    threads_used_ = on_team(threads, [&](int m, int members) {
      for (int t = m; t < threads; t += members) {
        const double start = wall_time();
        const std::size_t share_end = block_start_[block_of_thread_[t + 1]];
        for (int b = block_of_thread_[t + 1] - 1; b >= block_of_thread_[t]; --b) {
          force_block(b, share_end);
          index_halo_by_block(blocks_[b]);
        }
        thread_seconds_[t] += wall_time() - start;
      }
      if (members > 1)
        team_.team->barrier();
      for (int t = m; t < threads; t += members)
        add_halo_forces(t);
    });
  }
  return gather_block_tallies();
}

void DemSystem::index_grains_by_block() {
  // The block of every grain, for sorting the halo records (blocks change at rebuilds only).
  if (block_of_grain_for_ == block_start_)
    return;
  block_of_grain_.resize(particles.size());
  for (std::size_t b = 0; b + 1 < block_start_.size(); ++b)
    std::fill(block_of_grain_.begin() + block_start_[b],
              block_of_grain_.begin() + block_start_[b + 1], static_cast<std::uint8_t>(b));
  block_of_grain_for_ = block_start_;
}

void DemSystem::add_halo_forces(int t) {
  // Thread t adds the halo forces on its own blocks, reading only the records meant for them,
  // from the nearest earlier block down, as one thread adds them.
  ParticleSet& p = particles;
  for (int target = block_of_thread_[t]; target < block_of_thread_[t + 1]; ++target)
    for (int b = block_of_thread_[t] - 1; b >= 0; --b) {
      const BlockState& state = blocks_[b];
      for (std::uint32_t k = state.halo_start[target]; k < state.halo_start[target + 1]; ++k) {
        const HaloForce& h = state.halo[state.halo_order[k]];
        p.fx[h.grain] += h.fx;
        p.fy[h.grain] += h.fy;
        p.fz[h.grain] += h.fz;
      }
    }
}

ForceTally DemSystem::gather_block_tallies() {
  // In block order, whichever thread ran which block.
  last_contacts_ = {};
  last_joints_ = {};
  events_.clear();
  for (const BlockState& state : blocks_) {
    last_contacts_ += state.contacts;
    last_joints_ += state.joints;
    const EventCorrections& e = state.events;
    events_.impulses.insert(events_.impulses.end(), e.impulses.begin(), e.impulses.end());
    events_.dissipated_energy += e.dissipated_energy;
  }
  ForceTally t = last_contacts_;
  t += last_joints_;
  return t;
}

void DemSystem::end_step(double dt) {
  ParticleSet& p = particles;
  const double h = 0.5 * dt;
  auto kick = [&](std::size_t begin, std::size_t end) {
    kick_grains(p.vx.data(), p.vy.data(), p.vz.data(), p.fx.data(), p.fy.data(), p.fz.data(),
                p.inv_mass.data(), begin, end, h);
  };
  const std::size_t n = p.size();
  const int threads = active_threads(n);
  if (threads == 1) {
    kick(0, n);
  } else {
    on_team(threads, [&](int m, int members) {
      for (int t = m; t < threads; t += members) {
        const Range r = thread_range(t, threads, n);
        kick(r.begin, r.end);
      }
    });
  }
  for (const ImpulseCorrection& c : events_.impulses) {
    p.vx[c.i] += c.jx * p.inv_mass[c.i];
    p.vy[c.i] += c.jy * p.inv_mass[c.i];
    p.vz[c.i] += c.jz * p.inv_mass[c.i];
    if (c.j != boundary_index) {
      p.vx[c.j] -= c.jx * p.inv_mass[c.j];
      p.vy[c.j] -= c.jy * p.inv_mass[c.j];
      p.vz[c.j] -= c.jz * p.inv_mass[c.j];
    }
  }
}

std::size_t DemSystem::memory_bytes() const {
  const ParticleSet& p = particles;
  std::size_t b = sizeof(double) * 13 * p.x.capacity() + p.envelope.capacity();
  b += sizeof(double) * (vpx_.capacity() + vpy_.capacity() + vpz_.capacity()) +
       sizeof(FilterPoint) * filter_.capacity();
  for (const BlockState& s : blocks_)
    b += sizeof(BlockState) + sizeof(HaloForce) * s.halo.capacity() +
         sizeof(std::uint32_t) * (s.halo_start.capacity() + s.halo_order.capacity());
  b += block_of_grain_.capacity() + sizeof(std::size_t) * block_of_grain_for_.capacity();
  b += (2 * sizeof(std::uint32_t) + 2 * sizeof(double)) * joints.i.capacity();
  return b + neighbors.memory_bytes();
}

} // namespace softimpact::dem
