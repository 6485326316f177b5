#include "fem/material_tensors.h"

#include <deal.II/base/tensor.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/physics/transformations.h>

#include <cmath>

namespace softimpact::fem {
namespace {
// Voigt order 11, 22, 33, 23, 13, 12 and the tensor index pair of each.
constexpr unsigned int voigt_pair[6][2] = {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};

// Tensor entries equal Voigt entries when the Voigt shear strain is the engineering strain
// (gamma = 2 eps): sigma_12 = C66 gamma_12 = C1212 eps_12 + C1221 eps_21.
Stiffness from_voigt(const dealii::FullMatrix<double>& cv) {
  Stiffness c;
  for (unsigned int I = 0; I < 6; ++I)
    for (unsigned int J = 0; J < 6; ++J)
      c[voigt_pair[I][0]][voigt_pair[I][1]][voigt_pair[J][0]][voigt_pair[J][1]] = cv(I, J);
  return c;
}
} // namespace

Stiffness isotropic_stiffness(double young, double poisson) {
  const double lambda = young * poisson / ((1 + poisson) * (1 - 2 * poisson));
  const double mu = young / (2 * (1 + poisson));
  return lambda * dealii::outer_product(dealii::unit_symmetric_tensor<3>(),
                                        dealii::unit_symmetric_tensor<3>()) +
         2 * mu * dealii::identity_tensor<3>();
}

Stiffness orthotropic_ply_stiffness(const PlateParameters& p) {
  // Compliance from the engineering constants (nu_ij/E_i = nu_ji/E_j), then inverted.
  dealii::FullMatrix<double> s(6, 6), c(6, 6);
  s(0, 0) = 1 / p.E11;
  s(1, 1) = 1 / p.E22;
  s(2, 2) = 1 / p.E33;
  s(0, 1) = s(1, 0) = -p.nu12 / p.E11;
  s(0, 2) = s(2, 0) = -p.nu13 / p.E11;
  s(1, 2) = s(2, 1) = -p.nu23 / p.E22;
  s(3, 3) = 1 / p.G23;
  s(4, 4) = 1 / p.G13;
  s(5, 5) = 1 / p.G12;
  c.invert(s);
  return from_voigt(c);
}

Stiffness rotate_about_z(const Stiffness& c, double angle_deg) {
  const double angle = angle_deg * M_PI / 180.0;
  dealii::Tensor<1, 3> axis;
  axis[2] = 1.0;
  const auto rotation =
      dealii::Physics::Transformations::Rotations::rotation_matrix_3d(axis, angle);
  return dealii::Physics::Transformations::basis_transformation(c, rotation);
}

double thickness_wave_speed(const Stiffness& c, double density) {
  return std::sqrt(c[2][2][2][2] / density);
}

} // namespace softimpact::fem
