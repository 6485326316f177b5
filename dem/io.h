#pragma once
// Files of the DEM core: particles.csv, joints.csv, a ParaView .vtu of a bag, and the write
// discipline every output follows (temporary name, then rename: no half-written file).
#include "dem/forces.h"
#include "dem/particles.h"

#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>

namespace softimpact::dem {

// A malformed or missing input file; the message names the file and the line.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Writes through a temporary file in the same folder and renames it over path when write()
// returns; on any failure the temporary is removed and path is untouched. durable: the file
// reaches the disk before the rename and the rename before the return (fsync), so that a
// crash of the machine leaves the old file or the new one (checkpoints).
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                      bool durable = false);
// The same for a text in hand.
void write_text_atomically(const std::string& path, const std::string& text);

// The bytes of a whole file; std::runtime_error naming the path if it cannot be read.
std::string file_bytes(const std::string& path);

// particles.csv: id,x,y,z,radius,mass,stiffness,envelope (ids are 0..n-1 in order).
void write_particles_csv(std::ostream& out, const ParticleSet& p);
// joints.csv: i,j,rest_length (ids as in particles.csv).
void write_joints_csv(std::ostream& out, const JointSet& joints);
// How a .vtu shows the bag: lengths, velocities and forces multiplied by these (the scene's
// physical units, or 1), x and y then shifted by (x0, y0) (where the impact axis lies in the
// target's own frame), so that the bag and the target open as one scene.
struct VtuFrame {
  double length = 1, velocity = 1, force = 1, x0 = 0, y0 = 0;
};
// Grains (vertex cells: glyph them by "radius") and joints (lines), with each grain's
// envelope flag, velocity and force.
void write_vtu(std::ostream& out, const ParticleSet& p, const JointSet& joints,
               const VtuFrame& frame = {});

// Readers check the header, the column count, numbers, ranges (radius, mass, stiffness > 0,
// envelope 0/1, ids consecutive, joint ids in range and distinct, rest length > 0). Lines
// starting with '#' are comments. Joint stiffness is the series stiffness of its pair.
ParticleSet read_particles_csv(const std::string& path);
JointSet read_joints_csv(const std::string& path, const ParticleSet& p);

} // namespace softimpact::dem
