// The plate's product through K's upper triangle in 3 x 3 blocks (fem/symmetric_block_matrix.h)
// is the product of the whole matrix: on a symmetric matrix of scattered couplings between
// nodes, distributed over the ranks, the two agree to round-off in double and to the values'
// rounding in float. Run on 1 and on 2 ranks.
#include <gtest/gtest.h>

#include <deal.II/base/index_set.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <cmath>

#include "fem/plate_solver.h"
#include "fem/symmetric_block_matrix.h"

using namespace softimpact::fem;
namespace mpi = dealii::Utilities::MPI;

namespace {
// A symmetric value for the pair (r, c), from the pair alone.
double entry(unsigned int r, unsigned int c) {
  const unsigned int a = std::min(r, c), b = std::max(r, c);
  return a == b ? 10.0 + a % 7 : std::sin(0.37 * a + 1.91 * b);
}

// Nodes 0 .. n-1, each coupled to itself and to the nodes k + 1, k + 5 and k + 12 (mod n),
// with all 3 x 3 dofs of each pair; every dof also couples only to the next dof of its own
// node, so some blocks are partly empty. Rows are split over the ranks by whole nodes.
bool coupling(unsigned int nodes, unsigned int r, unsigned int c) {
  const unsigned int a = r / 3, b = c / 3, d = (b + nodes - a) % nodes, e = (a + nodes - b) % nodes;
  if (a == b)
    return true;
  return d == 1 || d == 5 || d == 12 || e == 1 || e == 5 || e == 12 ||
         (r % 3 == c % 3 && (d == 2 || e == 2));
}
double x_at(unsigned int i) {
  return std::cos(0.7 * i) + 0.1;
}
// x_at on this rank's rows: the products' input.
Vector x_on(const dealii::IndexSet& owned) {
  Vector x(owned, MPI_COMM_WORLD);
  for (const auto i : owned)
    x[i] = x_at(i);
  x.compress(dealii::VectorOperation::insert);
  return x;
}
struct Scattered {
  dealii::IndexSet owned;
  Matrix matrix;
};
void scattered_matrix(unsigned int nodes, Scattered& s) {
  const unsigned int ranks = mpi::n_mpi_processes(MPI_COMM_WORLD),
                     rank = mpi::this_mpi_process(MPI_COMM_WORLD), n = 3 * nodes;
  s.owned = dealii::IndexSet(n);
  s.owned.add_range(3 * (nodes * rank / ranks), 3 * (nodes * (rank + 1) / ranks));
  auto coupled = [nodes](unsigned int r, unsigned int c) { return coupling(nodes, r, c); };
  dealii::DynamicSparsityPattern pattern(n, n, s.owned);
  for (const auto r : s.owned)
    for (unsigned int c = 0; c < n; ++c)
      if (coupled(r, c))
        pattern.add(r, c);
  s.matrix.reinit(s.owned, s.owned, pattern, MPI_COMM_WORLD);
  for (const auto r : s.owned)
    for (unsigned int c = 0; c < n; ++c)
      if (coupled(r, c))
        s.matrix.set(r, c, entry(r, c));
  s.matrix.compress(dealii::VectorOperation::insert);
}
} // namespace

TEST(SymmetricBlock, ProductEqualsTheWholeMatrixs) {
  Scattered s;
  scattered_matrix(40, s);
  const Vector x = x_on(s.owned);
  Vector whole(s.owned, MPI_COMM_WORLD), upper(s.owned, MPI_COMM_WORLD);
  s.matrix.vmult(whole, x);
  const SymmetricBlockMatrix<double> stored(s.matrix);
  stored.vmult(upper, x);
  upper.add(-1.0, whole);
  EXPECT_LT(upper.linfty_norm(), 1e-14 * whole.linfty_norm());
  EXPECT_GT(whole.linfty_norm(), 1.0); // a product of some size was compared
}

// In float each value is rounded to within 2^-24 of itself and the sums are kept in double, so
// row r of the product is the exact one's within 2^-24 sum_c |A_rc x_c| (and double's
// round-off): the bound, not a tolerance fitted to the result.
TEST(SymmetricBlock, SinglePrecisionProductIsWithinItsValuesRounding) {
  Scattered s;
  const unsigned int nodes = 40;
  scattered_matrix(nodes, s);
  const Vector x = x_on(s.owned);
  Vector whole(s.owned, MPI_COMM_WORLD), single(s.owned, MPI_COMM_WORLD);
  s.matrix.vmult(whole, x);
  const SymmetricBlockMatrix<float> stored(s.matrix);
  stored.vmult(single, x);
  double largest_error = 0;
  for (const auto r : s.owned) {
    double bound = 0;
    for (unsigned int c = 0; c < 3 * nodes; ++c)
      if (coupling(nodes, r, c))
        bound += std::abs(entry(r, c) * x_at(c));
    bound = std::ldexp(bound, -24) * (1 + 1e-6) + 1e-14 * bound;
    const double error = std::abs(single[r] - whole[r]);
    EXPECT_LE(error, bound) << "row " << r;
    largest_error = std::max(largest_error, error);
  }
  // The values were rounded: a product in double would have met the bound too, unseen.
  EXPECT_GT(mpi::max(largest_error, MPI_COMM_WORLD), 1e-12 * whole.linfty_norm());
}

// The vector kernel and the scalar one make the same sums in the same order: the same bits,
// whichever the processor takes.
TEST(SymmetricBlock, TheVectorAndTheScalarKernelGiveTheSameBits) {
  Scattered s;
  scattered_matrix(40, s);
  const Vector x = x_on(s.owned);
  Vector wide(s.owned, MPI_COMM_WORLD), narrow(s.owned, MPI_COMM_WORLD);
  const SymmetricBlockMatrix<double> in_double(s.matrix);
  const SymmetricBlockMatrix<float> in_float(s.matrix);
  using Kernel = SymmetricBlockMatrix<double>::Kernel;
  in_double.vmult(wide, x);
  in_double.vmult(narrow, x, Kernel::scalar);
  for (const auto i : s.owned)
    EXPECT_EQ(wide[i], narrow[i]) << "double, row " << i;
  in_float.vmult(wide, x);
  in_float.vmult(narrow, x, SymmetricBlockMatrix<float>::Kernel::scalar);
  for (const auto i : s.owned)
    EXPECT_EQ(wide[i], narrow[i]) << "float, row " << i;
}

TEST(SymmetricBlock, RowsThatAreNotWholeBlocksAreRefused) {
  if (mpi::n_mpi_processes(MPI_COMM_WORLD) > 1)
    GTEST_SKIP() << "one rank: 20 rows in blocks of 3";
  dealii::IndexSet all(20);
  all.add_range(0, 20);
  dealii::DynamicSparsityPattern pattern(20, 20, all);
  for (unsigned int r = 0; r < 20; ++r)
    pattern.add(r, r);
  Matrix m;
  m.reinit(all, all, pattern, MPI_COMM_WORLD);
  m.compress(dealii::VectorOperation::insert);
  EXPECT_THROW(SymmetricBlockMatrix<double>{m}, std::invalid_argument);
}
