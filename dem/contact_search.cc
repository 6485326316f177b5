#include "dem/contact_search.h"

#include "dem/stability.h"
#include "dem/thread_team.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace softimpact::dem {

namespace {
std::atomic<std::size_t> next_generation{1};
}

std::size_t NeighborList::next_generation_number() {
  return next_generation++;
}

NeighborList::NeighborList(const NeighborList& o)
    : skin_(o.skin_), growth_(o.growth_), rebuilds_(o.rebuilds_),
      generation_(o.generation_ == 0 ? 0 : next_generation++), offsets_(o.offsets_),
      neighbors_(o.neighbors_), x0_(o.x0_), y0_(o.y0_), z0_(o.z0_), cell_start_(o.cell_start_),
      cell_of_(o.cell_of_), sorted_(o.sorted_), px_(o.px_), py_(o.py_), pz_(o.pz_), pr_(o.pr_),
      chunk_rows_(o.chunk_rows_), threads_(o.threads_), parallel_from_(o.parallel_from_),
      vector_scan_(o.vector_scan_) {}

NeighborList& NeighborList::operator=(const NeighborList& o) {
  if (this != &o) {
    NeighborList copy(o);
    *this = std::move(copy);
  }
  return *this;
}

bool NeighborList::skin_used_up(const ParticleSet& p, double max_displacement) const {
  // Two particles that each moved by d_max and grew by growth_ have closed their gap by at
  // most 2 (d_max + growth_): the list is safe while that stays below the skin.
  return x0_.size() != p.size() || 2.0 * (max_displacement + growth_) >= skin_;
}

bool NeighborList::needs_rebuild(const ParticleSet& p) const {
  if (x0_.size() != p.size())
    return true;
  double d2max = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = p.x[i] - x0_[i], dy = p.y[i] - y0_[i], dz = p.z[i] - z0_[i];
    d2max = std::max(d2max, dx * dx + dy * dy + dz * dz);
  }
  return skin_used_up(p, std::sqrt(d2max));
}

bool NeighborList::update_after_move(const ParticleSet& p, double max_displacement) {
  if (!skin_used_up(p, max_displacement))
    return false;
  build(p);
  return true;
}

bool NeighborList::update(const ParticleSet& p, bool force) {
  if (!force && !needs_rebuild(p))
    return false;
  build(p);
  return true;
}

namespace {

// The grains' bounding box and largest radius; a grain off to infinity is a diverged run.
struct Extent {
  double rmax = 0;
  double lo[3], hi[3];
};

Extent extent_of(const ParticleSet& p) {
  Extent e{0, {p.x[0], p.y[0], p.z[0]}, {p.x[0], p.y[0], p.z[0]}};
  for (std::size_t i = 0; i < p.size(); ++i) {
    e.rmax = std::max(e.rmax, p.radius[i]);
    const double c[3] = {p.x[i], p.y[i], p.z[i]};
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(c[a]))
        throw Diverged("particle " + std::to_string(i) + " has a non-finite position");
      e.lo[a] = std::min(e.lo[a], c[a]);
      e.hi[a] = std::max(e.hi[a], c[a]);
    }
  }
  return e;
}

// A cell at least as wide as the largest cut-off means all partners sit in the 27 cells
// around a particle. Grains that escape far from the bag would stretch the grid; widen the
// cells instead so that the grid never holds more than a few cells per particle (in floating
// point: a diverging run can put grains at 1e200).
double cell_width(const Extent& e, double skin, std::size_t n) {
  double cell = 2.0 * e.rmax + skin;
  const double max_cells = 4.0 * static_cast<double>(n) + 64.0;
  auto cells_for = [&](double c) {
    double total = 1;
    for (int a = 0; a < 3; ++a)
      total *= std::floor((e.hi[a] - e.lo[a]) / c) + 1;
    return total;
  };
  while (cells_for(cell) > max_cells)
    cell *= 1.25;
  return cell;
}

} // namespace

void NeighborList::build(const ParticleSet& p) {
  const std::size_t n = p.size();
  if (n >= std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("NeighborList: too many particles for 32-bit indices");
  ++rebuilds_;
  generation_ = next_generation++;
  growth_ = 0;
  x0_ = p.x;
  y0_ = p.y;
  z0_ = p.z;
  offsets_.assign(n + 1, 0);
  // Start from the last build's pair count (the packing changes little between builds).
  const std::size_t expected_pairs = neighbors_.size() + neighbors_.size() / 16 + 64;
  if (n == 0) {
    neighbors_.clear();
    return;
  }
  const Extent e = extent_of(p);
  const Grid grid = sort_into_cells(p, e.lo, e.hi, e.rmax, cell_width(e, skin_, n));
  list_pairs(p, grid, expected_pairs);
}

NeighborList::Grid NeighborList::sort_into_cells(const ParticleSet& p, const double lo[3],
                                                 const double hi[3], double rmax, double cell) {
  const std::size_t n = p.size();
  long dims[3];
  for (int a = 0; a < 3; ++a)
    dims[a] = static_cast<long>((hi[a] - lo[a]) / cell) + 1;
  const long ncell = dims[0] * dims[1] * dims[2];
  auto cell_index = [&](std::size_t i) {
    const double c[3] = {p.x[i], p.y[i], p.z[i]};
    long k[3];
    for (int a = 0; a < 3; ++a)
      k[a] = std::min<long>(dims[a] - 1, static_cast<long>((c[a] - lo[a]) / cell));
    return (k[2] * dims[1] + k[1]) * dims[0] + k[0];
  };

  // Counting sort of the particles by cell, stable so the build is deterministic; the
  // positions and cut-off radii are copied in that order, so that the scan of a cell reads
  // contiguous memory.
  cell_of_.resize(n);
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of_[i] = static_cast<std::uint32_t>(cell_index(i));
    ++cell_start_[cell_of_[i] + 1];
  }
  for (long c = 0; c < ncell; ++c)
    cell_start_[c + 1] += cell_start_[c];
  // Positions relative to the grid's corner, in single precision: the scan only decides which
  // pairs to list, so each cut-off is widened by more than the rounding of the differences,
  // which lists every pair within the cut-off (and perhaps a few just beyond, harmlessly).
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const float margin = static_cast<float>(8.0 * extent * std::numeric_limits<float>::epsilon() +
                                          1e-6 * (2.0 * rmax + skin_));
  const Grid grid{
      {dims[0], dims[1], dims[2]}, {lo[0], lo[1], lo[2]}, static_cast<float>(skin_), margin};
  sorted_.resize(n);
  for (auto* v : {&px_, &py_, &pz_, &pr_})
    v->resize(n);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t slot = fill[cell_of_[i]]++;
    sorted_[slot] = static_cast<std::uint32_t>(i);
    const Packed q = grid.packed(p, i);
    px_[slot] = q.x;
    py_[slot] = q.y;
    pz_[slot] = q.z;
    pr_[slot] = q.r;
  }
  return grid;
}

void NeighborList::list_pairs(const ParticleSet& p, const Grid& grid, std::size_t expected_pairs) {
  const std::size_t n = p.size();
  // Below a few thousand grains a build is too short to share.
  // With a team, one chunk per member; with OpenMP, four per thread, taken dynamically.
  const int chunks =
      threads_ > 1 && n >= parallel_from_ ? (team_.team ? team_.team->size() : 4 * threads_) : 1;
  if (chunks == 1) {
    neighbors_.clear();
    neighbors_.resize(expected_pairs);
    const std::size_t used = build_rows(p, grid, 0, n, neighbors_);
    neighbors_.resize(used);
    fit_capacity();
    return;
  }
  // Rows of consecutive chunks of grains, built concurrently into buffers of their own and
  // joined in order: the same list as one thread builds.
  chunk_rows_.resize(chunks);
  std::vector<std::size_t> used(chunks), base(chunks + 1, 0);
  auto build_chunk = [&](int c) {
    const std::size_t begin = n * c / chunks, end = n * (c + 1) / chunks;
    chunk_rows_[c].resize(expected_pairs / chunks + 64);
    used[c] = build_rows(p, grid, begin, end, chunk_rows_[c]);
  };
  auto join_counts = [&] {
    for (int c = 0; c < chunks; ++c)
      base[c + 1] = base[c] + used[c];
    neighbors_.resize(base[chunks]); // fills only what the list grew by
    fit_capacity();
  };
  auto place_chunk = [&](int c) {
    const std::size_t begin = n * c / chunks, end = n * (c + 1) / chunks;
    for (std::size_t i = begin; i < end; ++i)
      offsets_[i + 1] += static_cast<std::uint32_t>(base[c]);
    std::copy(chunk_rows_[c].begin(), chunk_rows_[c].begin() + used[c],
              neighbors_.begin() + base[c]);
  };
  if (ThreadTeam* team = team_.team) {
    // One chunk per member, in the member's part of the grains (which its steps also take),
    // built and placed by it: the rows never cross from one core to the other.
    team->run([&](int m) {
      const int members = team->size();
      for (int c = m; c < chunks; c += members)
        build_chunk(c);
      team->barrier();
      if (m == 0)
        join_counts();
      team->barrier();
      for (int c = m; c < chunks; c += members)
        place_chunk(c);
    });
    return;
  }
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (int c = 0; c < chunks; ++c)
    build_chunk(c);
  join_counts();
  for (int c = 0; c < chunks; ++c)
    place_chunk(c);
}

namespace {

struct ScanScratch {
  const float *x, *y, *z, *r;
  const std::uint32_t* id;
};

constexpr std::size_t scan_width = 16;

// The candidates [s0, s1) of the cell-ordered scratch that are partners of grain `self` (a
// later grain within the cut-off) appended to dst from `used`; returns the new end. Each
// candidate is stored and kept by advancing the end, without a branch.
std::size_t scan_scalar(const ScanScratch& c, std::uint32_t s0, std::uint32_t s1,
                        const NeighborList::Packed& pi, float ri, std::uint32_t self,
                        std::uint32_t* dst, std::size_t used) {
  for (std::uint32_t s = s0; s < s1; ++s) {
    const float dx = c.x[s] - pi.x, dy = c.y[s] - pi.y, dz = c.z[s] - pi.z;
    const float cut = ri + c.r[s];
    const std::uint32_t j = c.id[s];
    dst[used] = j;
    used += (j > self) & (dx * dx + dy * dy + dz * dz < cut * cut);
  }
  return used;
}

#if defined(__x86_64__)
// The same test on 16 candidates at a time, the kept ones compressed to the front of one
// store (dst must have scan_width slots of room past the candidates). The operations and
// their order are those of the scalar test: the same pairs, the same list.
__attribute__((target("avx512f"))) std::size_t scan_avx512(const ScanScratch& c, std::uint32_t s0,
                                                           std::uint32_t s1,
                                                           const NeighborList::Packed& pi, float ri,
                                                           std::uint32_t self, std::uint32_t* dst,
                                                           std::size_t used) {
  const __m512 xi = _mm512_set1_ps(pi.x), yi = _mm512_set1_ps(pi.y), zi = _mm512_set1_ps(pi.z);
  const __m512 rv = _mm512_set1_ps(ri);
  const __m512i me = _mm512_set1_epi32(static_cast<int>(self));
  for (std::uint32_t s = s0; s < s1; s += scan_width) {
    const std::uint32_t left = s1 - s;
    const __mmask16 live =
        left >= scan_width ? __mmask16(0xFFFF) : static_cast<__mmask16>((1u << left) - 1);
    const __m512 dx = _mm512_sub_ps(_mm512_maskz_loadu_ps(live, c.x + s), xi);
    const __m512 dy = _mm512_sub_ps(_mm512_maskz_loadu_ps(live, c.y + s), yi);
    const __m512 dz = _mm512_sub_ps(_mm512_maskz_loadu_ps(live, c.z + s), zi);
    const __m512 d2 = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy)),
                                    _mm512_mul_ps(dz, dz));
    const __m512 cut = _mm512_add_ps(rv, _mm512_maskz_loadu_ps(live, c.r + s));
    const __m512i ids = _mm512_maskz_loadu_epi32(live, c.id + s);
    __mmask16 keep = _mm512_mask_cmp_ps_mask(live, d2, _mm512_mul_ps(cut, cut), _CMP_LT_OQ);
    keep = _mm512_mask_cmpgt_epu32_mask(keep, ids, me);
    _mm512_storeu_si512(dst + used, _mm512_maskz_compress_epi32(keep, ids));
    used += static_cast<std::size_t>(__builtin_popcount(keep));
  }
  return used;
}

#endif

using ScanFunction = std::size_t (*)(const ScanScratch&, std::uint32_t, std::uint32_t,
                                     const NeighborList::Packed&, float, std::uint32_t,
                                     std::uint32_t*, std::size_t);

// The vector scan where the processor has AVX-512 (checked once).
ScanFunction scan_function() {
#if defined(__x86_64__)
  static const ScanFunction f = NeighborList::vector_scan_available() ? scan_avx512 : scan_scalar;
  return f;
#else
  return scan_scalar;
#endif
}

} // namespace

bool NeighborList::vector_scan_available() {
#if defined(__x86_64__)
  static const bool yes = __builtin_cpu_supports("avx512f");
  return yes;
#else
  return false;
#endif
}

// The rows of grains [begin, end) into out (resized as needed); offsets_[i + 1] receives the
// end of row i counted from the start of out. Returns the number of entries written.
std::size_t NeighborList::build_rows(const ParticleSet& p, const Grid& g, std::size_t begin,
                                     std::size_t end, std::vector<std::uint32_t>& out) {
  // Rows are written in place; out must hold the accepted pairs plus one scan's candidates
  // beyond them.
  std::size_t used = 0;
  auto ensure = [&](std::size_t extra) {
    if (out.size() < used + extra)
      out.resize(std::max(out.size() + out.size() / 2, used + extra));
  };
  const long* dims = g.dims;
  const ScanScratch scratch{px_.data(), py_.data(), pz_.data(), pr_.data(), sorted_.data()};
  const auto scan = vector_scan_ ? scan_function() : scan_scalar;
  for (std::size_t i = begin; i < end; ++i) {
    const long c = cell_of_[i];
    const long cx = c % dims[0], cy = (c / dims[0]) % dims[1], cz = c / (dims[0] * dims[1]);
    const Packed pi = g.packed(p, i);
    const float ri = pi.r + g.skin;
    const std::uint32_t self = static_cast<std::uint32_t>(i);
    const std::size_t row = used;
    for (long dz = -1; dz <= 1; ++dz) {
      const long kz = cz + dz;
      if (kz < 0 || kz >= dims[2])
        continue;
      for (long dy = -1; dy <= 1; ++dy) {
        const long ky = cy + dy;
        if (ky < 0 || ky >= dims[1])
          continue;
        // The three cells along x are contiguous in the sorted order: one range.
        const long row_start = (kz * dims[1] + ky) * dims[0];
        const long kx0 = std::max<long>(cx - 1, 0), kx1 = std::min<long>(cx + 1, dims[0] - 1);
        const std::uint32_t s0 = cell_start_[row_start + kx0];
        const std::uint32_t s1 = cell_start_[row_start + kx1 + 1];
        // Room for one vector store past the candidates.
        ensure(s1 - s0 + scan_width);
        used = scan(scratch, s0, s1, pi, ri, self, out.data(), used);
      }
    }
    // Sorted partners make the force loop walk memory forwards and keep the order of the
    // floating-point sums independent of the cell layout.
    std::sort(out.begin() + row, out.begin() + used);
    offsets_[i + 1] = static_cast<std::uint32_t>(used);
  }
  return used;
}

// Growing a list while building it can leave half of it unused: give that back, keeping
// room for a sixteenth more pairs at the next build.
void NeighborList::fit_capacity() {
  if (neighbors_.capacity() > neighbors_.size() + neighbors_.size() / 8 + 64) {
    std::vector<std::uint32_t> fitted;
    fitted.reserve(neighbors_.size() + neighbors_.size() / 16 + 64);
    fitted.assign(neighbors_.begin(), neighbors_.end());
    neighbors_.swap(fitted);
  }
}

std::size_t NeighborList::memory_bytes() const {
  return sizeof(std::uint32_t) *
             (offsets_.capacity() + neighbors_.capacity() + cell_start_.capacity() +
              cell_of_.capacity() + sorted_.capacity()) +
         sizeof(float) * (px_.capacity() + py_.capacity() + pz_.capacity() + pr_.capacity()) +
         [&] {
           std::size_t b = 0;
           for (const auto& c : chunk_rows_)
             b += sizeof(std::uint32_t) * c.capacity();
           return b;
         }() +
         sizeof(double) * (x0_.capacity() + y0_.capacity() + z0_.capacity());
}

} // namespace softimpact::dem
