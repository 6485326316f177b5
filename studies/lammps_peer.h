#pragma once
// LAMMPS as a side-by-side peer of one impact run: our contact law, joints and wall written
// as LAMMPS settings (docs/performance.md: `pair_style gran/hooke`, `fix wall/gran`, tension-only
// joints as `bond_style table`, one table per rest length), Debian's `lmp` run on them, and the
// bag's momentum read back from its log as window forces.
#include "coupling/scene.h"
#include "dem/impactor_builder.h"

#include <string>
#include <vector>

namespace softimpact::studies {

struct LammpsRun {
  bool ran = false;
  std::string why; // when it did not run
  double loop_seconds = 0;
  long steps = 0;
  std::vector<double> t, f;     // window ends and forces, from the bag's momentum change
  std::size_t joint_tables = 0; // bond types: one per distinct rest length
};

// Writes bag.data, in.bag and joints/ into dir and runs `lmp` there for `steps` steps of the
// scene's dt, the bag at the scene's speed and gap above the plane z = 0.
LammpsRun run_lammps(const dem::Impactor& bag, const coupling::Scene& s, long steps,
                     const std::string& dir);

} // namespace softimpact::studies
