#include "dem/cube_file.h"

#include "dem/io.h"

#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>

namespace softimpact::dem {

CompactedCube read_cube_file(const std::string& path, const std::string& key, int per_side,
                             std::string& why) {
  std::ifstream in(path, std::ios::binary);
  std::string head;
  std::getline(in, head);
  const std::string body{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::size_t bar = head.find(" | "), sum = head.rfind(" | sum ");
  CompactedCube cube;
  if (head.rfind("# ", 0) != 0 || bar == std::string::npos || head.substr(2, bar - 2) != key) {
    why = "has another key or no header";
    return cube;
  }
  if (sum == std::string::npos || sum <= bar || head.substr(sum + 7) != fnv1a_hex(body)) {
    why = "does not match its checksum (truncated, edited, or of an older version)";
    return cube;
  }
  std::istringstream rep(head.substr(bar + 3, sum - bar - 3));
  CompactionReport& r = cube.report;
  int conv = 0;
  rep >> cube.side >> r.steps >> conv >> r.solid_fraction >> r.core_solid_fraction >>
      r.mean_overlap >> r.contacts_per_grain >> r.growth;
  if (!rep) {
    why = "has a header that does not read";
    return cube;
  }
  r.converged = conv != 0;
  r.box_side = cube.side;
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
  write_particles_csv(body, cube.grains);
  write_atomically(path, [&](std::ostream& o) {
    o << "# " << key << " | " << std::setprecision(17) << cube.side << ' ' << r.steps << ' '
      << int(r.converged) << ' ' << r.solid_fraction << ' ' << r.core_solid_fraction << ' '
      << r.mean_overlap << ' ' << r.contacts_per_grain << ' ' << r.growth << " | sum "
      << fnv1a_hex(body.str()) << "\n"
      << body.str();
  });
}

} // namespace softimpact::dem
