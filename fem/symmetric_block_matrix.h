// The plate's stiffness stored once more, for its stepping methods' K u: the upper triangle
// only, in 3 x 3 blocks (one per pair of nodes: a node's three displacement dofs are numbered
// together), the values in Number. The explicit plate's cost is this product, bound by memory
// traffic: the upper triangle holds a third of PETSc's general matrix's bytes, and in float
// (Number = float: each value rounded to 2^-24 of itself, the sums kept in double) a third
// again (docs/performance.md). The blocks coupling a rank's rows to other ranks' columns are
// stored whole, so that a product needs those columns' values and sends nothing back. Internal
// header (includes deal.II's PETSc types).
#pragma once

#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace softimpact::fem {

template <typename Number> class SymmetricBlockMatrix {
public:
  // A copy of `a` (symmetric, distributed by rows of whole 3 x 3 blocks). Throws
  // std::invalid_argument if a rank's rows do not split into such blocks.
  explicit SymmetricBlockMatrix(const dealii::PETScWrappers::MPI::SparseMatrix& a);

  // dst = A src (collective: the other ranks' columns are fetched first). The kernel: four
  // doubles wide where the processor has AVX2, else one lane at a time, with the same sums in
  // the same order (the same bits); `scalar` takes the second anyway (tests).
  enum class Kernel { fastest, scalar };
  void vmult(dealii::PETScWrappers::MPI::Vector& dst, const dealii::PETScWrappers::MPI::Vector& src,
             Kernel kernel = Kernel::fastest) const;

  // The bytes of values and column numbers one product reads on this rank.
  std::size_t bytes() const;

private:
  struct Blocks {
    std::vector<std::uint32_t> start, column; // block CSR
    std::vector<Number> value;                // 9 per block, row by row
  };
  void add_upper(double* y, const double* x, Kernel kernel) const;
  void add_ghosts(double* y, const double* ghosts) const;

  Blocks upper_;  // this rank's columns at or right of the diagonal; columns local block numbers
  Blocks others_; // other ranks' columns; columns: ghost block numbers
  mutable std::vector<double> x4_, y4_; // the vector kernel's x and y, four to a node
  bool one_rank_ = true;
  mutable dealii::PETScWrappers::MPI::Vector ghosted_; // src with the other ranks' columns
};

} // namespace softimpact::fem
