#pragma once
// Failure onset in a ply, from its stresses in the ply's material axes (1 along the fibre, 2
// across it in the ply's plane, 3 through the thickness), by the criteria of the field. Onset
// only: nothing degrades (docs/damage.md). deal.II-free: the criteria are plain functions.
//
// Each criterion gives an Onset: its index as its authors wrote it (onset at 1) and the load
// factor to onset, the number the stress state is multiplied by (proportional loading) to
// reach index 1 (the strength ratio; infinite when no multiple reaches it). For a criterion
// homogeneous of degree d in the stresses, factor = index^(-1/d); for the others (Tsai-Wu,
// Hashin's matrix compression) the factor solves the criterion at lambda * stress, and the
// factor is the number to compare across criteria.
#include <array>
#include <limits>

namespace softimpact::fem {

// Stresses [Pa], Voigt order: s11, s22, s33, t23, t13, t12.
using PlyStress = std::array<double, 6>;

// Ply strengths [Pa] (positive numbers, compressive ones too) and the mode II toughness.
// Defaults IM7/8552: Camanho, Maimi and Davila, Compos Sci Technol 67 (2007) 2715 (Xt, Xc,
// Yt, Yc, S12, G_IIc); S23 from the fracture angle in transverse compression, 53 degrees,
// S23 = Yc / (2 tan 53) (Davila, Camanho and Rose, J Compos Mater 39 (2005) 323, LaRC03);
// Zt = Yt and S13 = S12 by transverse isotropy.
struct PlyStrengths {
  double Xt = 2326.2e6, Xc = 1200.1e6, Yt = 62.3e6, Yc = 199.8e6, S12 = 92.3e6, S23 = 75.3e6,
         Zt = 62.3e6, S13 = 92.3e6;
  double G_IIc = 788.0; // [N/m]
};

struct Onset {
  double index = 0;
  double load_factor = std::numeric_limits<double>::infinity();
};

// Hashin (1980), 3D, four modes. A mode whose sign condition does not hold (fibre tension
// under s11 < 0, ...) has index 0. The shear terms (t12, t13) enter both fibre tension and
// the matrix modes, as Hashin wrote them.
struct HashinModes {
  Onset fibre_tension, fibre_compression, matrix_tension, matrix_compression;
};
HashinModes hashin(const PlyStress& s, const PlyStrengths& k);

// Tsai-Wu, 3D, F_ij* = -1/2 for every pair of normal stresses (F_ij = -sqrt(F_ii F_jj) / 2);
// through-thickness compression taken at Yc (transverse isotropy). Index = 1 / load factor.
Onset tsai_wu(const PlyStress& s, const PlyStrengths& k);

// Maximum stress: the largest of each stress over its strength (s33 < 0 over Yc).
Onset max_stress(const PlyStress& s, const PlyStrengths& k);

// Delamination onset at an interface (Brewer and Lagace 1988): (<s33>/Zt)^2 + (t13/S13)^2 +
// (t23/S23)^2, <x> = max(x, 0), from the interlaminar stresses in one ply's material axes.
Onset delamination(const PlyStress& s, const PlyStrengths& k);

// Isotropic plates: von Mises over the yield strength, the largest principal stress over the
// tensile strength (stresses in any axes).
Onset von_mises(const PlyStress& s, double yield);
Onset max_principal(const PlyStress& s, double tensile);

// The stresses of the laminate's axes (x, y, z) in the material axes of a ply whose fibre is
// at angle_deg about +z from +x.
PlyStress to_ply_axes(const PlyStress& laminate, double angle_deg);

} // namespace softimpact::fem
