// Particle-particle contacts (eqs. 1, 3, 4, 6, 7): the candidate filter, the vectorised
// contact law and the scatter of the forces.
#include "dem/pair_forces.h"

#include "dem/contact_law.h"
#include "dem/event_correction.h"

#include <algorithm>
#include <cmath>
#if defined(__x86_64__)
#include <immintrin.h>
#endif
#include <vector>

namespace softimpact::dem {

namespace {

// Candidates of the neighbour list that touch, or are close enough to have touched during the
// step, are first gathered without a branch (most candidates only sit inside the skin). The
// contact law then runs over that buffer in two passes: one without branches or stores to
// shared arrays, which the compiler vectorises (square roots and divisions of several
// contacts at once), and one that scatters the forces and sums the tallies in buffer order.
// Both passes do per contact exactly the operations of a plain loop, in the same order.
constexpr std::size_t close_buffer = 256;

// Room past the buffer for one vector store of the filter.
constexpr std::size_t filter_width = 8;

struct CloseBuffer {
  std::uint32_t i[close_buffer + filter_width], j[close_buffer + filter_width];
  // Force on j (minus: on i), elastic energy, dashpot power, overlap; zero when separated.
  double fx[close_buffer], fy[close_buffer], fz[close_buffer];
  double energy[close_buffer], power[close_buffer], delta[close_buffer];
  // 1 or 0, as doubles: flags of the width of the data vectorise on every x86-64.
  double touching[close_buffer], event[close_buffer];
  std::size_t count = 0;
};

struct PairData {
  const double *x, *y, *z, *r, *m, *K, *vx, *vy, *vz;
  double alpha, min_force, dt;
};

// The geometry and constants of pair (i, j): unit vector from i towards j, overlap, its rate
// (growing when j moves towards i along the line of centres), stiffness and dashpot. One
// definition for the vectorised pass and for the event corrections, so both see the same bits.
struct PairState {
  double ex, ey, ez, delta, delta_dot, k, c;
  bool touching;
};

inline PairState pair_state(const double* x, const double* y, const double* z, const double* r,
                            const double* m, const double* K, const double* vx, const double* vy,
                            const double* vz, double alpha, std::uint32_t i, std::uint32_t j) {
  PairState s;
  const double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
  const double rsum = r[i] + r[j];
  const double d2 = dx * dx + dy * dy + dz * dz;
  const double dist = std::sqrt(d2);
  const double inv_d = 1.0 / dist;
  s.ex = dx * inv_d;
  s.ey = dy * inv_d;
  s.ez = dz * inv_d;
  s.delta = rsum - dist;
  s.delta_dot = -((vx[j] - vx[i]) * s.ex + (vy[j] - vy[i]) * s.ey + (vz[j] - vz[i]) * s.ez);
  pair_stiffness_and_damping(K[i], K[j], m[i], m[j], alpha, s.k, s.c);
  s.touching = d2 < rsum * rsum;
  return s;
}

// The contact law of every buffered pair, without branches: everything is computed for
// every pair and the results of separated pairs are multiplied by zero (exact for the others).
// Vectorised; the AVX2 version (chosen at run time where the processor has it) does the same
// operations, without contraction into fused multiply-adds: the same bits.
__attribute__((target_clones("avx2", "default"))) void evaluate_close_pairs(const PairData& d,
                                                                            CloseBuffer& b) {
  const std::size_t n = b.count;
  const double* __restrict x = d.x;
  const double* __restrict y = d.y;
  const double* __restrict z = d.z;
  const double* __restrict r = d.r;
  const double* __restrict m = d.m;
  const double* __restrict K = d.K;
  const double* __restrict vx = d.vx;
  const double* __restrict vy = d.vy;
  const double* __restrict vz = d.vz;
  const std::uint32_t* __restrict bi = b.i;
  const std::uint32_t* __restrict bj = b.j;
  double* __restrict bfx = b.fx;
  double* __restrict bfy = b.fy;
  double* __restrict bfz = b.fz;
  double* __restrict energy = b.energy;
  double* __restrict power = b.power;
  double* __restrict overlap = b.delta;
  double* __restrict touching_of = b.touching;
  double* __restrict event_of = b.event;
  const double alpha = d.alpha, min_force = d.min_force, dt = d.dt;
  // The buffers written here are never read in the loop.
#pragma GCC ivdep
  for (std::size_t c = 0; c < n; ++c) {
    const PairState s = pair_state(x, y, z, r, m, K, vx, vy, vz, alpha, bi[c], bj[c]);
    const double ex = s.ex, ey = s.ey, ez = s.ez, delta = s.delta, delta_dot = s.delta_dot;
    const double k = s.k, damping = s.c;
    const bool touching = s.touching;
    const double on = touching ? 1.0 : 0.0;
    const double f = on * contact_force(k, damping, delta, delta_dot, min_force);
    // Closed inside the step, or opened inside it (separated now, closed at its start);
    // bitwise operators keep the loop free of branches.
    const bool closed = touching & (delta_dot > 0) & (delta < dt * delta_dot);
    const bool opened = !touching & (delta_dot < 0) & (delta - dt * delta_dot > 0);
    bfx[c] = f * ex;
    bfy[c] = f * ey;
    bfz[c] = f * ez;
    energy[c] = on * (0.5 * k * delta * delta);
    power[c] = on * ((f - k * delta) * delta_dot);
    overlap[c] = on * delta;
    touching_of[c] = on;
    event_of[c] = closed | opened ? 1.0 : 0.0;
  }
}

// The impulse correction of one buffered pair that opened or closed inside the step.
void record_event(const PairData& d, std::uint32_t i, std::uint32_t j, EventCorrections& events) {
  const PairState s = pair_state(d.x, d.y, d.z, d.r, d.m, d.K, d.vx, d.vy, d.vz, d.alpha, i, j);
  const EventImpulse e = s.touching
                             ? closing_correction(s.c, s.delta, s.delta_dot, d.min_force, d.dt)
                             : opening_correction(s.c, s.delta, s.delta_dot, d.min_force, d.dt);
  events.impulses.push_back({i, j, -e.impulse * s.ex, -e.impulse * s.ey, -e.impulse * s.ez});
  events.dissipated_energy += e.work;
}

// Separated pairs carry zeros, so the scatter runs without a branch (adding zero leaves a
// force unchanged, up to the sign of a zero).
void apply_close_pairs(const PairData& d, CloseBuffer& b, EventCorrections* events,
                       const ForceArrays& out, ForceTally& t) {
  evaluate_close_pairs(d, b);
  double* fx = out.fx;
  double* fy = out.fy;
  double* fz = out.fz;
  double active = 0;
  for (std::size_t c = 0; c < b.count; ++c) {
    const std::uint32_t i = b.i[c], j = b.j[c];
    if (events && b.event[c] != 0)
      record_event(d, i, j, *events);
    fx[i] -= b.fx[c];
    fy[i] -= b.fy[c];
    fz[i] -= b.fz[c];
    if (j < out.owned_end) {
      fx[j] += b.fx[c];
      fy[j] += b.fy[c];
      fz[j] += b.fz[c];
    } else {
      out.halo->push_back({j, b.fx[c], b.fy[c], b.fz[c]});
    }
    t.elastic_energy += b.energy[c];
    t.dissipated_power += b.power[c];
    t.overlap_sum += b.delta[c];
    active += b.touching[c];
  }
  t.active += static_cast<std::size_t>(active);
  b.count = 0;
}

#if defined(__x86_64__)
// The filter on 8 candidates of a row at a time, where the processor has AVX-512 (for its
// masks and compressed stores on 8 lanes): the partners' points loaded whole and transposed
// (gathers are slower here), the kept partners compressed to the front of one store. The
// same operations in the same order as the scalar filter, so the same pairs in the same
// order. Takes the rows of grains from `i` on while they fit in the buffer; returns the first
// grain not taken.
__attribute__((target("avx512f,avx512vl"))) std::size_t
filter_rows_avx512(const FilterPoint* q, float margin, const std::uint32_t* off,
                   const std::uint32_t* nb, std::size_t i, std::size_t end, CloseBuffer& b) {
  constexpr std::uint32_t w = filter_width;
  const __m256 vmargin = _mm256_set1_ps(margin);
  std::size_t count = b.count;
  for (; i < end; ++i) {
    const std::uint32_t s0 = off[i], s1 = off[i + 1];
    if (count + (s1 - s0) > close_buffer)
      break;
    const FilterPoint qi = q[i];
    const __m256 xi = _mm256_set1_ps(qi.x), yi = _mm256_set1_ps(qi.y), zi = _mm256_set1_ps(qi.z);
    const __m256 ri = _mm256_set1_ps(qi.reach);
    const __m256i me = _mm256_set1_epi32(static_cast<int>(i));
    for (std::uint32_t s = s0; s < s1; s += w) {
      const std::uint32_t left = s1 - s;
      const __mmask8 live = left >= w ? __mmask8(0xFF) : static_cast<__mmask8>((1u << left) - 1);
      const __m256i j = _mm256_maskz_loadu_epi32(live, nb + s);
      alignas(32) std::uint32_t jj[8];
      _mm256_store_si256(reinterpret_cast<__m256i*>(jj), j);
      __m128 r[8];
      for (std::uint32_t k = 0; k < w; ++k)
        r[k] = _mm_loadu_ps(&q[jj[k]].x);
      // The 8 points (x, y, z, reach) transposed into vectors of x, y, z and reach, lane k
      // holding point k (lanes past the row read grain 0, and are masked off).
      const __m256 a0 = _mm256_set_m128(r[4], r[0]), a1 = _mm256_set_m128(r[5], r[1]);
      const __m256 a2 = _mm256_set_m128(r[6], r[2]), a3 = _mm256_set_m128(r[7], r[3]);
      const __m256 t0 = _mm256_unpacklo_ps(a0, a1), t1 = _mm256_unpackhi_ps(a0, a1);
      const __m256 t2 = _mm256_unpacklo_ps(a2, a3), t3 = _mm256_unpackhi_ps(a2, a3);
      const __m256 gx = _mm256_shuffle_ps(t0, t2, 0x44), gy = _mm256_shuffle_ps(t0, t2, 0xEE);
      const __m256 gz = _mm256_shuffle_ps(t1, t3, 0x44), gr = _mm256_shuffle_ps(t1, t3, 0xEE);
      const __m256 dx = _mm256_sub_ps(gx, xi), dy = _mm256_sub_ps(gy, yi),
                   dz = _mm256_sub_ps(gz, zi);
      const __m256 cut = _mm256_add_ps(_mm256_add_ps(ri, gr), vmargin);
      const __m256 d2 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy)),
                                      _mm256_mul_ps(dz, dz));
      const __mmask8 keep = _mm256_mask_cmp_ps_mask(live, d2, _mm256_mul_ps(cut, cut), _CMP_LT_OQ);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.j + count),
                          _mm256_maskz_compress_epi32(keep, j));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.i + count), me);
      count += static_cast<std::size_t>(__builtin_popcount(keep));
    }
  }
  b.count = count;
  return i;
}

#endif

} // namespace

bool vector_filter_available() {
#if defined(__x86_64__)
  static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  return yes;
#else
  return false;
#endif
}

ForceTally add_pair_forces(const ParticleSet& p, StepContext v, const NeighborList& nl,
                           const ContactModel& model, std::size_t begin, std::size_t end,
                           const ForceArrays& out) {
  ForceTally t;
  const auto& off = nl.offsets();
  const std::uint32_t* nb = nl.neighbors().data();
  const PairData d{
      p.x.data(), p.y.data(), p.z.data(), p.radius.data(), p.mass.data(),   p.stiffness.data(),
      v.x,        v.y,        v.z,        model.alpha,     model.min_force, v.dt};
  const double* x = d.x;
  const double* y = d.y;
  const double* z = d.z;
  CloseBuffer b;
  // Gathers the candidates of grains [begin, end) that pass `close(i, j)`; the buffer is
  // applied whenever it is full (where does not matter: pairs keep their order).
  auto gather = [&](auto close, std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i) {
      const std::uint32_t gi = static_cast<std::uint32_t>(i);
      for (std::uint32_t s = off[i], s1 = off[i + 1]; s < s1;) {
        if (b.count == close_buffer)
          apply_close_pairs(d, b, v.events, out, t);
        const std::uint32_t piece =
            std::min<std::uint32_t>(s1, s + static_cast<std::uint32_t>(close_buffer - b.count));
        std::size_t count = b.count;
        for (; s < piece; ++s) {
          const std::uint32_t j = nb[s];
          b.i[count] = gi;
          b.j[count] = j;
          count += close(i, j);
        }
        b.count = count;
      }
    }
  };
  // A separated pair can only have been in contact at the start of the step if its gap is
  // below the distance both grains cover in one step: each grain's radius is widened by that
  // distance (v.filter: per grain; otherwise by the largest speed). The contact law decides
  // again in double precision, so a filter that lets a few more pairs through changes nothing.
  if (v.filter) {
    const FilterPoint* q = v.filter;
    const float margin = v.filter_margin;
    const auto close = [&](std::size_t i, std::uint32_t j) {
      const FilterPoint qi = q[i], qj = q[j];
      const float dx = qj.x - qi.x, dy = qj.y - qi.y, dz = qj.z - qi.z;
      const float cut = qi.reach + qj.reach + margin;
      return dx * dx + dy * dy + dz * dz < cut * cut;
    };
#if defined(__x86_64__)
    if (v.vector_filter && vector_filter_available()) {
      for (std::size_t i = begin; i < end;) {
        i = filter_rows_avx512(q, margin, off.data(), nb, i, end, b);
        if (i == end)
          break;
        if (b.count > 0) {
          apply_close_pairs(d, b, v.events, out, t); // row i did not fit: make room
        } else {
          gather(close, i, i + 1); // a row longer than the whole buffer, in pieces
          ++i;
        }
      }
    } else
#endif
    {
      gather(close, begin, end);
    }
  } else {
    std::vector<double> widened = p.radius;
    if (v.events)
      for (double& ri : widened)
        ri += v.max_speed * v.dt;
    const double* cut_radius = widened.data();
    gather(
        [&](std::size_t i, std::uint32_t j) {
          const double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
          const double cut = cut_radius[i] + cut_radius[j];
          return dx * dx + dy * dy + dz * dz < cut * cut;
        },
        begin, end);
  }
  apply_close_pairs(d, b, v.events, out, t);
  return t;
}

ForceTally add_pair_forces(ParticleSet& p, StepContext v, const NeighborList& nl,
                           const ContactModel& model) {
  return add_pair_forces(p, v, nl, model, 0, p.size(),
                         ForceArrays{p.fx.data(), p.fy.data(), p.fz.data()});
}

} // namespace softimpact::dem
