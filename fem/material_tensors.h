// Elastic stiffness tensors (deal.II SymmetricTensor<4,3>), SI.
#pragma once

#include <deal.II/base/symmetric_tensor.h>

#include "fem/plate_parameters.h"

namespace softimpact::fem {

using Stiffness = dealii::SymmetricTensor<4, 3>;

Stiffness isotropic_stiffness(double young, double poisson);
// Ply axes: 1 = fibre (x before rotation), 2 = in-plane transverse, 3 = thickness (z).
Stiffness orthotropic_ply_stiffness(const PlateParameters& p);
// Rotates a ply by angle_deg about +z: the fibre then points along (cos, sin, 0).
Stiffness rotate_about_z(const Stiffness& c, double angle_deg);
// Through-thickness wave speed sqrt(C3333/rho), used to explain the explicit step.
double thickness_wave_speed(const Stiffness& c, double density);

} // namespace softimpact::fem
