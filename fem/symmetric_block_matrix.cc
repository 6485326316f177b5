#include "fem/symmetric_block_matrix.h"

#include "fem/local_values.h"

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>

#if defined(__x86_64__) || defined(__i386__)
#define SOFTIMPACT_X86 1
#include <immintrin.h>
#endif
#include <petscmat.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace softimpact::fem {

namespace {
constexpr PetscInt block = 3;

void check(PetscErrorCode e, const char* what) {
  if (e != 0)
    throw std::runtime_error(std::string("PETSc failed in ") + what + " (error " +
                             std::to_string(e) + ")");
}

using BlockRow = std::map<std::uint32_t, std::array<double, 9>>;

// The other ranks' columns of this rank's rows, as whole blocks (all three dofs of a node).
dealii::IndexSet ghost_blocks(Mat a, PetscInt first, PetscInt end, PetscInt size) {
  dealii::IndexSet ghosts(size);
  for (PetscInt row = first; row < end; ++row) {
    PetscInt n = 0;
    const PetscInt* c = nullptr;
    check(MatGetRow(a, row, &n, &c, nullptr), "MatGetRow");
    for (PetscInt k = 0; k < n; ++k)
      if (c[k] < first || c[k] >= end)
        ghosts.add_range(c[k] / block * block, c[k] / block * block + block);
    check(MatRestoreRow(a, row, &n, &c, nullptr), "MatRestoreRow");
  }
  ghosts.compress();
  return ghosts;
}

// Appends a block row; false if a value has no finite Number (a float past 3.4e38).
template <typename Number>
bool append(const BlockRow& row, std::vector<std::uint32_t>& column, std::vector<Number>& value) {
  bool finite = true;
  for (const auto& [j, v] : row) {
    column.push_back(j);
    for (const double x : v) {
      value.push_back(static_cast<Number>(x));
      finite = finite && std::isfinite(value.back());
    }
  }
  return finite;
}

#ifdef SOFTIMPACT_X86
// The row products and their mirrors four doubles wide, on x and y laid out four to a node
// (x's fourth lane zero, y's scratch). A block's rows are loaded as four values each (the
// values carry one of padding for the last block's); the row products are summed lane by
// lane and reduced once per block row, the mirrors are the rows times x_b's broadcast entries.
// Taken where the processor has AVX2; no fused multiply-adds, so that add_upper_scalar, which
// makes the same sums in the same order, gives the same bits.
__attribute__((target("avx2"))) double lane_sum(__m256d v) {
  const __m128d h = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
  return _mm_cvtsd_f64(_mm_add_sd(h, _mm_unpackhi_pd(h, h))); // (v0 + v2) + (v1 + v3)
}

__attribute__((target("avx2"))) __m256d row_of(const float* a) {
  return _mm256_cvtps_pd(_mm_loadu_ps(a));
}
__attribute__((target("avx2"))) __m256d row_of(const double* a) {
  return _mm256_loadu_pd(a);
}

template <typename Number>
__attribute__((target("avx2"))) void
add_upper_avx2(const std::uint32_t* start, const std::uint32_t* column, const Number* value,
               std::size_t rows, double* y4, const double* x4) {
  for (std::size_t b = 0; b < rows; ++b) {
    const __m256d xb0 = _mm256_broadcast_sd(x4 + 4 * b), xb1 = _mm256_broadcast_sd(x4 + 4 * b + 1),
                  xb2 = _mm256_broadcast_sd(x4 + 4 * b + 2);
    __m256d s0 = _mm256_setzero_pd(), s1 = s0, s2 = s0;
    for (std::uint32_t k = start[b]; k < start[b + 1]; ++k) {
      const std::size_t j = column[k];
      const Number* A = value + 9 * std::size_t(k);
      const __m256d r0 = row_of(A), r1 = row_of(A + 3), r2 = row_of(A + 6);
      const __m256d xj = _mm256_loadu_pd(x4 + 4 * j); // its fourth lane is zero
      s0 = _mm256_add_pd(s0, _mm256_mul_pd(r0, xj));
      s1 = _mm256_add_pd(s1, _mm256_mul_pd(r1, xj));
      s2 = _mm256_add_pd(s2, _mm256_mul_pd(r2, xj));
      if (j == b)
        continue;
      double* yj = y4 + 4 * j;
      const __m256d mirror = _mm256_add_pd(
          _mm256_add_pd(_mm256_mul_pd(r0, xb0), _mm256_mul_pd(r1, xb1)), _mm256_mul_pd(r2, xb2));
      _mm256_storeu_pd(yj, _mm256_add_pd(_mm256_loadu_pd(yj), mirror));
    }
    y4[4 * b] += lane_sum(s0);
    y4[4 * b + 1] += lane_sum(s1);
    y4[4 * b + 2] += lane_sum(s2);
  }
}

#endif

// The same sums in the same order, one lane at a time (processors without AVX2).
template <typename Number>
void add_upper_scalar(const std::uint32_t* start, const std::uint32_t* column, const Number* value,
                      std::size_t rows, double* y, const double* x) {
  for (std::size_t b = 0; b < rows; ++b) {
    const double* xb = x + block * b;
    double s[block][block] = {};
    for (std::uint32_t k = start[b]; k < start[b + 1]; ++k) {
      const std::size_t j = column[k];
      const Number* A = value + 9 * std::size_t(k); // row by row
      const double* xj = x + block * j;
      for (int r = 0; r < block; ++r)
        for (int c = 0; c < block; ++c)
          s[r][c] += A[block * r + c] * xj[c];
      if (j == b)
        continue; // the diagonal block is whole: no mirror
      double* yj = y + block * j;
      for (int c = 0; c < block; ++c)
        yj[c] += (A[c] * xb[0] + A[block + c] * xb[1]) + A[2 * block + c] * xb[2];
    }
    for (int r = 0; r < block; ++r)
      y[block * b + r] += (s[r][0] + s[r][2]) + (s[r][1] + 0.0);
  }
}

bool has_avx2() {
#ifdef SOFTIMPACT_X86
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
#else
  return false;
#endif
}
} // namespace

template <typename Number>
SymmetricBlockMatrix<Number>::SymmetricBlockMatrix(
    const dealii::PETScWrappers::MPI::SparseMatrix& a) {
  const Mat source = static_cast<Mat>(a);
  PetscInt first = 0, end = 0, rows = 0, cols = 0;
  check(MatGetOwnershipRange(source, &first, &end), "MatGetOwnershipRange");
  check(MatGetSize(source, &rows, &cols), "MatGetSize");
  const bool whole = first % block == 0 && end % block == 0 && rows % block == 0 && rows == cols;
  if (dealii::Utilities::MPI::min(whole ? 1 : 0, a.get_mpi_communicator()) == 0)
    throw std::invalid_argument("SymmetricBlockMatrix: a rank's rows are not whole 3 x 3 blocks");
  const dealii::IndexSet ghosts = ghost_blocks(source, first, end, rows);
  one_rank_ = dealii::Utilities::MPI::n_mpi_processes(a.get_mpi_communicator()) == 1;
  if (!one_rank_) {
    dealii::IndexSet owned(rows);
    owned.add_range(first, end);
    ghosted_.reinit(owned, ghosts, a.get_mpi_communicator());
  }

  upper_.start = {0};
  others_.start = {0};
  bool finite = true;
  for (PetscInt b = 0; b < (end - first) / block; ++b) {
    BlockRow upper, others;
    for (PetscInt r = 0; r < block; ++r) {
      const PetscInt row = first + b * block + r;
      PetscInt n = 0;
      const PetscInt* c = nullptr;
      const PetscScalar* v = nullptr;
      check(MatGetRow(source, row, &n, &c, &v), "MatGetRow");
      for (PetscInt k = 0; k < n; ++k) {
        const bool mine = c[k] >= first && c[k] < end;
        const auto j = static_cast<std::uint32_t>(mine ? (c[k] - first) / block
                                                       : ghosts.index_within_set(c[k]) / block);
        if (!mine)
          others[j][r * block + c[k] % block] = v[k];
        else if (j >= static_cast<std::uint32_t>(b))
          upper[j][r * block + c[k] % block] = v[k];
      }
      check(MatRestoreRow(source, row, &n, &c, &v), "MatRestoreRow");
    }
    finite = append(upper, upper_.column, upper_.value) && finite;
    finite = append(others, others_.column, others_.value) && finite;
    upper_.start.push_back(static_cast<std::uint32_t>(upper_.column.size()));
    others_.start.push_back(static_cast<std::uint32_t>(others_.column.size()));
  }
  upper_.value.push_back(0); // the vector loads' padding
  // Every rank says, so that none is left waiting in a product the others never make.
  if (dealii::Utilities::MPI::min(finite ? 1 : 0, a.get_mpi_communicator()) == 0)
    throw std::invalid_argument(std::string("SymmetricBlockMatrix: a stiffness value has no "
                                            "finite ") +
                                (std::is_same_v<Number, float> ? "float (past 3.4e38)" : "value"));
}

template <typename Number>
void SymmetricBlockMatrix<Number>::add_upper(double* y, const double* x, Kernel kernel) const {
  const std::size_t rows = upper_.start.size() - 1;
  if (!has_avx2() || kernel == Kernel::scalar)
    return add_upper_scalar(upper_.start.data(), upper_.column.data(), upper_.value.data(), rows, y,
                            x);
#ifdef SOFTIMPACT_X86
  x4_.assign(4 * rows, 0.0);
  y4_.assign(4 * rows, 0.0);
  for (std::size_t i = 0; i < rows; ++i)
    for (int r = 0; r < block; ++r)
      x4_[4 * i + r] = x[block * i + r];
  add_upper_avx2(upper_.start.data(), upper_.column.data(), upper_.value.data(), rows, y4_.data(),
                 x4_.data());
  for (std::size_t i = 0; i < rows; ++i)
    for (int r = 0; r < block; ++r)
      y[block * i + r] += y4_[4 * i + r];
#endif
}

template <typename Number>
void SymmetricBlockMatrix<Number>::add_ghosts(double* y, const double* ghosts) const {
  const std::size_t rows = others_.start.size() - 1;
  for (std::size_t b = 0; b < rows; ++b)
    for (std::uint32_t k = others_.start[b]; k < others_.start[b + 1]; ++k) {
      const Number* A = others_.value.data() + 9 * std::size_t(k);
      const double* xj = ghosts + block * std::size_t(others_.column[k]);
      for (int r = 0; r < block; ++r)
        y[block * b + r] += A[3 * r] * xj[0] + A[3 * r + 1] * xj[1] + A[3 * r + 2] * xj[2];
    }
}

template <typename Number>
void SymmetricBlockMatrix<Number>::vmult(dealii::PETScWrappers::MPI::Vector& dst,
                                         const dealii::PETScWrappers::MPI::Vector& src,
                                         Kernel kernel) const {
  Vec local = nullptr; // src with the other ranks' columns after this rank's entries
  if (!one_rank_) {
    ghosted_ = src; // copies this rank's entries and fetches the others' columns
    check(VecGhostGetLocalForm(ghosted_, &local), "VecGhostGetLocalForm");
  }
  {
    const ConstLocalValues x(one_rank_ ? static_cast<Vec>(src) : local);
    LocalValues y(dst);
    const std::size_t n = block * (upper_.start.size() - 1);
    std::fill(y.data(), y.data() + n, 0.0);
    add_upper(y.data(), x.data(), kernel);
    if (!one_rank_)
      add_ghosts(y.data(), x.data() + n);
  }
  if (!one_rank_)
    check(VecGhostRestoreLocalForm(ghosted_, &local), "VecGhostRestoreLocalForm");
}

template <typename Number> std::size_t SymmetricBlockMatrix<Number>::bytes() const {
  std::size_t b = 0;
  for (const Blocks* p : {&upper_, &others_})
    b += p->start.size() * sizeof(std::uint32_t) + p->column.size() * sizeof(std::uint32_t) +
         p->value.size() * sizeof(Number);
  return b;
}

template class SymmetricBlockMatrix<float>;
template class SymmetricBlockMatrix<double>;

} // namespace softimpact::fem
