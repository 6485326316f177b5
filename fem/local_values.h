// This rank's entries of a PETSc vector as a plain array, for the loops that run at every step
// (deal.II's element access goes through PETSc once per entry). Internal header.
#pragma once

#include <deal.II/lac/petsc_vector.h>

#include <petscvec.h>

#include <cstddef>
#include <stdexcept>

namespace softimpact::fem {

class LocalValues {
public:
  explicit LocalValues(dealii::PETScWrappers::MPI::Vector& x) : vec_(x) {
    if (VecGetArray(vec_, &p_) != 0)
      throw std::runtime_error("PETSc failed in VecGetArray");
  }
  ~LocalValues() { VecRestoreArray(vec_, &p_); }
  LocalValues(const LocalValues&) = delete;
  LocalValues& operator=(const LocalValues&) = delete;
  double& operator[](std::size_t i) { return p_[i]; }

private:
  Vec vec_;
  PetscScalar* p_ = nullptr;
};

class ConstLocalValues {
public:
  explicit ConstLocalValues(const dealii::PETScWrappers::MPI::Vector& x) : vec_(x) {
    if (VecGetArrayRead(vec_, &p_) != 0)
      throw std::runtime_error("PETSc failed in VecGetArrayRead");
  }
  ~ConstLocalValues() { VecRestoreArrayRead(vec_, &p_); }
  ConstLocalValues(const ConstLocalValues&) = delete;
  ConstLocalValues& operator=(const ConstLocalValues&) = delete;
  double operator[](std::size_t i) const { return p_[i]; }

private:
  Vec vec_;
  const PetscScalar* p_ = nullptr;
};

} // namespace softimpact::fem
