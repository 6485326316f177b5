#include "fem/laminate.h"

#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace softimpact::fem {
namespace {

std::invalid_argument bad_layup(const std::string& layup, const std::string& why) {
  return std::invalid_argument("Layup '" + layup + "': " + why +
                               " (expected e.g. [45/0/-45/90]_2s, [0/90/0], [0/90]_s)");
}

double parse_angle(const std::string& layup, const std::string& text) {
  std::size_t used = 0;
  double angle = 0.0;
  try {
    angle = std::stod(text, &used);
  } catch (const std::exception&) {
    throw bad_layup(layup, "'" + text + "' is not an angle");
  }
  if (used != text.size())
    throw bad_layup(layup, "'" + text + "' is not an angle");
  if (!(std::abs(angle) <= 180.0))
    throw bad_layup(layup, "angle " + text + " outside [-180, 180]");
  return angle;
}

} // namespace

std::vector<double> parse_layup(const std::string& layup_in) {
  std::string layup;
  for (char c : layup_in)
    if (!std::isspace(static_cast<unsigned char>(c)))
      layup += c;
  const auto open = layup.find('[');
  const auto close = layup.find(']');
  if (open != 0 || close == std::string::npos)
    throw bad_layup(layup_in, "missing [ ]");

  std::vector<double> base;
  std::stringstream list(layup.substr(1, close - 1));
  for (std::string item; std::getline(list, item, '/');)
    base.push_back(parse_angle(layup_in, item));
  if (base.empty())
    throw bad_layup(layup_in, "no plies");

  std::string suffix = layup.substr(close + 1);
  unsigned int repeat = 1;
  bool symmetric = false;
  if (!suffix.empty()) {
    if (suffix[0] != '_')
      throw bad_layup(layup_in, "suffix must start with _");
    suffix = suffix.substr(1);
    if (!suffix.empty() && (suffix.back() == 's' || suffix.back() == 'S')) {
      symmetric = true;
      suffix.pop_back();
    }
    if (!suffix.empty()) {
      for (char c : suffix)
        if (!std::isdigit(static_cast<unsigned char>(c)))
          throw bad_layup(layup_in, "bad repeat count");
      // More digits than any allowed count: refused as out of range, not overflowed.
      repeat = suffix.size() > 4 ? 0 : static_cast<unsigned int>(std::stoul(suffix));
      if (repeat == 0 || repeat > 1000)
        throw bad_layup(layup_in, "repeat count outside [1, 1000]");
    }
  }
  std::vector<double> angles;
  for (unsigned int r = 0; r < repeat; ++r)
    angles.insert(angles.end(), base.begin(), base.end());
  if (symmetric)
    angles.insert(angles.end(), angles.rbegin(), angles.rend());
  return angles;
}

std::vector<PlyGroup> group_plies(const std::vector<double>& angles_deg, double thickness) {
  if (angles_deg.empty())
    throw std::invalid_argument("group_plies: empty layup");
  const double t_ply = thickness / static_cast<double>(angles_deg.size());
  std::vector<PlyGroup> groups;
  for (std::size_t i = 0; i < angles_deg.size(); ++i) {
    const double z_top = -t_ply * static_cast<double>(i);
    if (!groups.empty() && groups.back().angle_deg == angles_deg[i]) {
      groups.back().z_bottom = z_top - t_ply;
      ++groups.back().n_plies;
    } else {
      groups.push_back(PlyGroup{angles_deg[i], z_top - t_ply, z_top, 1});
    }
  }
  groups.back().z_bottom = -thickness; // exact, no accumulated round-off
  return groups;
}

} // namespace softimpact::fem
