#include "dem/cube_file.h"

#include "dem/checked_file.h"
#include "dem/io.h"

#include <iomanip>
#include <sstream>

namespace softimpact::dem {

namespace {

// Version 3: the checked-file format (dem/checked_file.h) with the compaction report as the
// body's first line, behind "# report " (a CSV comment), then particles.csv.
constexpr FileFormat cube_format{"cube", 4};

bool read_report(const std::string& body, CompactedCube& cube) {
  std::istringstream rep(body.substr(0, body.find('\n')));
  std::string hash, word;
  CompactionReport& r = cube.report;
  int conv = 0;
  rep >> hash >> word >> cube.side >> r.steps >> conv >> r.solid_fraction >>
      r.core_solid_fraction >> r.mean_overlap >> r.contacts_per_grain >> r.growth;
  r.converged = conv != 0;
  r.box_side = cube.side;
  return rep && hash == "#" && word == "report";
}

} // namespace

CompactedCube read_cube_file(const std::string& path, const std::string& key, int per_side,
                             std::string& why) {
  CompactedCube cube;
  // A line of particles.csv holds eight numbers of at most 25 characters.
  const std::uintmax_t largest = 65536 + 256ull * per_side * per_side * per_side;
  const CheckedBody file = read_checked_file(path, cube_format, key, largest);
  if (!file.ok()) {
    why = file.why;
    return cube;
  }
  if (!read_report(file.body, cube)) {
    why = "has a report that does not read";
    return cube;
  }
  try {
    cube.grains = read_particles_csv(path);
  } catch (const InputError& e) {
    why = std::string("does not read (") + e.what() + ")";
    return cube;
  }
  const std::size_t expected = static_cast<std::size_t>(per_side) * per_side * per_side;
  if (cube.grains.size() != expected)
    why =
        "holds " + std::to_string(cube.grains.size()) + " grains, not " + std::to_string(expected);
  return cube;
}

void write_cube_file(const std::string& path, const std::string& key, const CompactedCube& cube) {
  const CompactionReport& r = cube.report;
  std::ostringstream body;
  body << "# report " << std::setprecision(17) << cube.side << ' ' << r.steps << ' '
       << int(r.converged) << ' ' << r.solid_fraction << ' ' << r.core_solid_fraction << ' '
       << r.mean_overlap << ' ' << r.contacts_per_grain << ' ' << r.growth << '\n';
  write_particles_csv(body, cube.grains);
  write_checked_file(path, cube_format, key, body.str());
}

} // namespace softimpact::dem
