#pragma once
// A run's time series for ParaView: at the end of every force window, the bag's grains
// (position, velocity, force, envelope flag), the load map's grid of that window (force and
// pressure on the target's plane), and for a plate the plate's mesh (displacement, velocity,
// stress, and the window's pressure on its top face) and its plies' failure indices, listed in one
// impact.pvd that opens as one scene. In SI and in the plate's frame when the scene has units, else
// in r_moy and T_c.
#include "coupling/damage_watch.h"
#include "coupling/elastic_target.h"
#include "coupling/load_map.h"
#include "coupling/scene.h"
#include "dem/system.h"

#include <string>
#include <vector>

namespace softimpact::coupling {

class Snapshots {
public:
  // dir: the run's folder (impact.pvd, vtk/); plate: the deformable target, or null; writer:
  // whether this process writes files (rank 0; every rank takes part in the plate's).
  // frames: where the frames wait for finish() (empty: dir/vtk.partial, which a failure
  // removes; a checkpoint's folder keeps them instead, for the run it resumes).
  Snapshots(const std::string& dir, const Scene& s, coupling::ElasticTarget* target, bool writer,
            const std::string& frames = "");
  // The frames taken so far, for checkpoints (their files stay where they were written).
  void save_state(dem::StateWriter& w) const;
  void restore_state(dem::StateReader& r);
  // The damage watch whose indices each frame shows too (its plies and interfaces), taken
  // before the frame of the same window; null: none.
  void show_damage(const DamageWatch* watch) { damage_ = watch; }
  // At the end of window k, with the DEM's state of now (t: the window's end, in T_c).
  void take(std::size_t k, double t, const dem::DemSystem& sys);
  // After the run: each window's load grid, then the frames replace the folder's vtk/ and
  // impact.pvd lists them. Until then they are in vtk.partial/, which a run that fails
  // removes (the destructor): the previous series stays whole.
  void finish(const coupling::LoadMap& map);
  ~Snapshots();
  Snapshots(const Snapshots&) = delete;
  Snapshots& operator=(const Snapshots&) = delete;

private:
  std::string dir_, frames_; // the run's folder, and the frames' until finish()
  coupling::ElasticTarget* target_;
  bool writer_;
  dem::VtuFrame frame_;
  double time_unit_, window_;
  std::vector<double> times_;             // window ends, in the files' time unit
  std::vector<std::string> target_files_; // the body's file per window (empty: none)
  const DamageWatch* damage_ = nullptr;
  std::vector<std::vector<std::string>> damage_files_; // per window
  bool finished_ = false, owns_frames_ = true;
};

} // namespace softimpact::coupling
