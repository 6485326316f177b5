#pragma once
// The one place where the DEM's non-dimensional quantities (lengths in r_moy, masses in M_moy,
// stiffnesses in K_moy, times in T_c = sqrt(M_moy / K_moy)) become SI quantities, which the
// plate and the spring-mass target use.
namespace softimpact::coupling {

struct PhysicalScales {
  double length = 0;    // r_moy [m]
  double mass = 0;      // M_moy [kg]
  double stiffness = 0; // K_moy [N/m]
  bool active() const { return length > 0; }
  double time() const;     // T_c [s]
  double force() const;    // K_moy r_moy [N]
  double energy() const;   // K_moy r_moy^2 [J]
  double velocity() const; // r_moy / T_c [m/s]
};

// The default coupled scene (docs/coupled_scene.md): glass beads of r_moy = 1 mm,
// 2500 kg/m^3, T_c = 1 us.
PhysicalScales glass_bead_scales();

} // namespace softimpact::coupling
