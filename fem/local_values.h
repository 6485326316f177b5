// This rank's entries of a PETSc vector (a deal.II one converts) as a plain array, for the loops
// that run at every step (deal.II's element access goes through PETSc once per entry); the
// array is handed back when the object goes. Internal header.
#pragma once

#include <deal.II/lac/petsc_vector.h>

#include <petscvec.h>

#include <cstddef>
#include <stdexcept>

namespace softimpact::fem {

class LocalValues {
public:
  explicit LocalValues(Vec x) : vec_(x) {
    if (VecGetArray(vec_, &p_) != 0)
      throw std::runtime_error("PETSc failed in VecGetArray");
  }
  ~LocalValues() { VecRestoreArray(vec_, &p_); }
  LocalValues(const LocalValues&) = delete;
  LocalValues& operator=(const LocalValues&) = delete;
  double& operator[](std::size_t i) { return p_[i]; }
  double* data() { return p_; }

private:
  Vec vec_;
  PetscScalar* p_ = nullptr;
};

class ConstLocalValues {
public:
  explicit ConstLocalValues(Vec x) : vec_(x) {
    if (VecGetArrayRead(vec_, &p_) != 0)
      throw std::runtime_error("PETSc failed in VecGetArrayRead");
  }
  ~ConstLocalValues() { VecRestoreArrayRead(vec_, &p_); }
  ConstLocalValues(const ConstLocalValues&) = delete;
  ConstLocalValues& operator=(const ConstLocalValues&) = delete;
  double operator[](std::size_t i) const { return p_[i]; }
  const double* data() const { return p_; }

private:
  Vec vec_;
  const PetscScalar* p_ = nullptr;
};

} // namespace softimpact::fem
