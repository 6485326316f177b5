// The plate's stiffness stored once more, for its stepping methods' K u: the upper triangle
// only, in 3 x 3 blocks (one per pair of nodes: a node's three displacement dofs are numbered
// together). The explicit plate's cost is that product, bound by memory traffic; this copy
// holds a third of the general sparse matrix's bytes. Internal header (includes deal.II's
// PETSc types).
#pragma once

#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>

#include <petscmat.h>

namespace softimpact::fem {

class SymmetricBlockMatrix {
public:
  // A copy of `a` (symmetric, with block-structured rows of `block` dofs): its upper triangle,
  // distributed as `a` is. Throws if `a`'s rows do not split into such blocks.
  SymmetricBlockMatrix(const dealii::PETScWrappers::MPI::SparseMatrix& a, int block);
  ~SymmetricBlockMatrix();
  SymmetricBlockMatrix(const SymmetricBlockMatrix&) = delete;
  SymmetricBlockMatrix& operator=(const SymmetricBlockMatrix&) = delete;

  // dst = A src.
  void vmult(dealii::PETScWrappers::MPI::Vector& dst,
             const dealii::PETScWrappers::MPI::Vector& src) const;

private:
  Mat mat_ = nullptr;
};

} // namespace softimpact::fem
