#include "dem/cube_cache.h"

#include "dem/digest.h"
#include "dem/io.h"

#include <cstdlib>
#include <iomanip>
#include <sstream>

namespace softimpact::dem {

std::string cube_cache_directory(const std::string& chosen) {
  if (!chosen.empty())
    return chosen;
  if (const char* c = std::getenv("SOFTIMPACT_CACHE"); c && *c)
    return c;
  if (const char* h = std::getenv("HOME"); h && *h)
    return std::string(h) + "/.cache/softimpact";
  return ".softimpact-cache";
}

std::string cube_key(const GrainParameters& g, const CompactionParameters& c, int n) {
  std::ostringstream o;
  o << std::setprecision(17) << "v2 seed=" << g.seed << " spread=" << g.radius_spread
    << " trunc=" << g.radius_truncation << " K=" << g.stiffness << " n=" << n
    << " overlap=" << c.target_overlap << " alpha=" << c.alpha << " drag=" << c.drag
    << " growth=" << c.max_growth_rate << " dt=" << c.dt << " max=" << c.max_steps;
  return o.str();
}

std::string cube_cache_path(const std::string& directory, const std::string& key) {
  return directory + "/cube-" + sha256_hex(key).substr(0, 16) + ".csv";
}

} // namespace softimpact::dem
