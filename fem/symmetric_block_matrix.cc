#include "fem/symmetric_block_matrix.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace softimpact::fem {

namespace {
void check(PetscErrorCode e, const char* what) {
  if (e != 0)
    throw std::runtime_error(std::string("PETSc failed in ") + what + " (error " +
                             std::to_string(e) + ")");
}
} // namespace

SymmetricBlockMatrix::SymmetricBlockMatrix(const dealii::PETScWrappers::MPI::SparseMatrix& a,
                                           int block) {
  const Mat source = static_cast<Mat>(a);
  PetscInt first = 0, end = 0, rows = 0, cols = 0;
  check(MatGetOwnershipRange(source, &first, &end), "MatGetOwnershipRange");
  check(MatGetSize(source, &rows, &cols), "MatGetSize");
  if (first % block != 0 || end % block != 0 || rows % block != 0)
    throw std::invalid_argument("SymmetricBlockMatrix: a rank's rows are not whole blocks");
  const PetscInt local = end - first, blocks = local / block;

  // Preallocation: the upper blocks of each block row, on this rank's columns and on others'.
  PetscInt col_first = 0, col_end = 0;
  check(MatGetOwnershipRangeColumn(source, &col_first, &col_end), "MatGetOwnershipRangeColumn");
  std::vector<PetscInt> diagonal(blocks, 0), off(blocks, 0);
  for (PetscInt b = 0; b < blocks; ++b) {
    std::vector<PetscInt> seen;
    for (int r = 0; r < block; ++r) {
      const PetscInt row = first + b * block + r;
      PetscInt n = 0;
      const PetscInt* c = nullptr;
      check(MatGetRow(source, row, &n, &c, nullptr), "MatGetRow");
      for (PetscInt k = 0; k < n; ++k)
        if (c[k] / block >= row / block)
          seen.push_back(c[k] / block);
      check(MatRestoreRow(source, row, &n, &c, nullptr), "MatRestoreRow");
    }
    std::sort(seen.begin(), seen.end());
    seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
    for (PetscInt j : seen)
      ++(j * block >= col_first && j * block < col_end ? diagonal[b] : off[b]);
  }
  MPI_Comm comm = PetscObjectComm(reinterpret_cast<PetscObject>(source));
  check(MatCreate(comm, &mat_), "MatCreate");
  check(MatSetSizes(mat_, local, local, rows, cols), "MatSetSizes");
  check(MatSetType(mat_, MATSBAIJ), "MatSetType");
  check(MatSetBlockSize(mat_, block), "MatSetBlockSize");
  check(MatSeqSBAIJSetPreallocation(mat_, block, 0, diagonal.data()), "preallocation");
  check(MatMPISBAIJSetPreallocation(mat_, block, 0, diagonal.data(), 0, off.data()),
        "preallocation");
  check(MatSetOption(mat_, MAT_IGNORE_LOWER_TRIANGULAR, PETSC_TRUE), "MatSetOption");
  for (PetscInt row = first; row < end; ++row) {
    PetscInt n = 0;
    const PetscInt* c = nullptr;
    const PetscScalar* v = nullptr;
    check(MatGetRow(source, row, &n, &c, &v), "MatGetRow");
    check(MatSetValues(mat_, 1, &row, n, c, v, INSERT_VALUES), "MatSetValues");
    check(MatRestoreRow(source, row, &n, &c, &v), "MatRestoreRow");
  }
  check(MatAssemblyBegin(mat_, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  check(MatAssemblyEnd(mat_, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
}

SymmetricBlockMatrix::~SymmetricBlockMatrix() {
  if (mat_)
    MatDestroy(&mat_);
}

void SymmetricBlockMatrix::vmult(dealii::PETScWrappers::MPI::Vector& dst,
                                 const dealii::PETScWrappers::MPI::Vector& src) const {
  check(MatMult(mat_, src, dst), "MatMult");
}

} // namespace softimpact::fem
