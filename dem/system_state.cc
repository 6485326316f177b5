// The DEM system's state for checkpoints (system.h): what the next step reads, as bits.
#include "dem/system.h"

namespace softimpact::dem {

namespace {

void save_particles(StateWriter& w, const ParticleSet& p) {
  w.section("particles");
  for (const std::vector<double>* a : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.fx, &p.fy, &p.fz,
                                       &p.radius, &p.mass, &p.inv_mass, &p.stiffness})
    w.put(*a);
  w.put(p.envelope);
}

void restore_particles(StateReader& r, ParticleSet& p) {
  r.section("particles");
  for (std::vector<double>* a : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.fx, &p.fy, &p.fz,
                                 &p.radius, &p.mass, &p.inv_mass, &p.stiffness}) {
    r.get(*a);
    if (a->size() != p.x.size())
      throw StateError("the state's grains have arrays of different lengths");
  }
  r.get(p.envelope);
  if (p.envelope.size() != p.x.size())
    throw StateError("the state's grains have arrays of different lengths");
}

void save_joints(StateWriter& w, const JointSet& j) {
  w.section("joints");
  w.put(j.i);
  w.put(j.j);
  w.put(j.rest_length);
  w.put(j.stiffness);
}

void restore_joints(StateReader& r, JointSet& j, std::size_t grains) {
  r.section("joints");
  r.get(j.i);
  r.get(j.j);
  r.get(j.rest_length);
  r.get(j.stiffness);
  const std::size_t m = j.i.size();
  if (j.j.size() != m || j.rest_length.size() != m || j.stiffness.size() != m)
    throw StateError("the state's joints have arrays of different lengths");
  for (std::size_t b = 0; b < m; ++b)
    if (j.i[b] >= grains || j.j[b] >= grains)
      throw StateError("a joint of the state names a grain it does not have");
}

} // namespace

void NeighborList::save_state(StateWriter& w) const {
  w.section("neighbours");
  w.put(skin_);
  w.put(growth_);
  w.put<std::uint64_t>(rebuilds_);
  w.put<std::uint8_t>(generation_ != 0);
  w.put(offsets_);
  w.put(neighbors_);
  w.put(x0_);
  w.put(y0_);
  w.put(z0_);
}

void NeighborList::restore_state(StateReader& r) {
  r.section("neighbours");
  r.get(skin_);
  r.get(growth_);
  rebuilds_ = r.get<std::uint64_t>();
  const bool built = r.get<std::uint8_t>() != 0;
  r.get(offsets_);
  r.get(neighbors_);
  r.get(x0_);
  r.get(y0_);
  r.get(z0_);
  const std::size_t n = x0_.size();
  const bool whole = built ? offsets_.size() == n + 1 && offsets_.front() == 0 &&
                                 offsets_.back() == neighbors_.size()
                           : n == 0 && offsets_.empty() && neighbors_.empty();
  if (!whole || y0_.size() != n || z0_.size() != n)
    throw StateError("the state's neighbour list does not hold together");
  for (std::size_t i = 0; i + 1 < offsets_.size(); ++i)
    if (offsets_[i] > offsets_[i + 1])
      throw StateError("the state's neighbour list does not hold together");
  for (std::uint32_t j : neighbors_)
    if (j >= n)
      throw StateError("the state's neighbour list names a grain it does not have");
  // Walls and targets that keep lists on the terms of a build refresh theirs.
  generation_ = built ? next_generation_number() : 0;
}

void DemSystem::save_state(StateWriter& w) const {
  w.section("dem system");
  save_particles(w, particles);
  save_joints(w, joints);
  neighbors.save_state(w);
  w.section("frame");
  for (int a = 0; a < 3; ++a) {
    w.put(origin_[a]);
    w.put(frame_[a]);
  }
  w.put(moved_);
  w.put(last_contacts_);
  w.put(last_joints_);
}

void DemSystem::restore_state(StateReader& r) {
  r.section("dem system");
  restore_particles(r, particles);
  restore_joints(r, joints, particles.size());
  neighbors.restore_state(r);
  if (neighbors.built_x().size() != particles.size())
    throw StateError("the state's neighbour list is not of its grains");
  r.section("frame");
  for (int a = 0; a < 3; ++a) {
    r.get(origin_[a]);
    r.get(frame_[a]);
  }
  r.get(moved_);
  r.get(last_contacts_);
  r.get(last_joints_);
  filter_.clear(); // begin_step makes the filter's copy
  block_of_grain_for_.clear();
  block_of_thread_.clear();
  set_blocks(); // the blocks of the force evaluation that made the saved forces
}

} // namespace softimpact::dem
