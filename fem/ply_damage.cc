#include "fem/ply_damage.h"

#include <algorithm>
#include <stdexcept>

#include "fem/laminate.h"

namespace softimpact::fem {

namespace {

bool isotropic(const PlateParameters& p) {
  return p.material == MaterialType::isotropic;
}

// The plies' fibre angles, top first (an isotropic plate: one layer of no angle).
std::vector<double> ply_angles(const PlateParameters& p) {
  return isotropic(p) ? std::vector<double>{0.0} : parse_layup(p.layup);
}

// The index and load factor of each mode at one ply point (material axes) or interface.
std::vector<Onset> ply_onsets(const PlateParameters& p, const std::vector<DamageMode>& modes,
                              const PlyStress& laminate, double angle_deg) {
  const PlyStress s = isotropic(p) ? laminate : to_ply_axes(laminate, angle_deg);
  const HashinModes h = isotropic(p) ? HashinModes{} : hashin(s, p.strengths);
  std::vector<Onset> out;
  for (const DamageMode m : modes)
    switch (m) {
    case DamageMode::fibre_tension:
      out.push_back(h.fibre_tension);
      break;
    case DamageMode::fibre_compression:
      out.push_back(h.fibre_compression);
      break;
    case DamageMode::matrix_tension:
      out.push_back(h.matrix_tension);
      break;
    case DamageMode::matrix_compression:
      out.push_back(h.matrix_compression);
      break;
    case DamageMode::tsai_wu:
      out.push_back(tsai_wu(s, p.strengths));
      break;
    case DamageMode::max_stress:
      out.push_back(max_stress(s, p.strengths));
      break;
    case DamageMode::von_mises:
      out.push_back(von_mises(s, p.yield_strength));
      break;
    case DamageMode::max_principal:
      out.push_back(max_principal(s, p.tensile_strength));
      break;
    case DamageMode::delamination:
      out.push_back(delamination(s, p.strengths));
      break;
    }
  return out;
}

// Onset nearer than before: the smaller load factor (the index breaks a tie of two infinite
// factors, where nothing reaches onset).
bool nearer(const Onset& o, const Hotspot& h) {
  return o.load_factor < h.load_factor || (o.load_factor == h.load_factor && o.index > h.index);
}

} // namespace

std::string mode_name(DamageMode m) {
  static const std::pair<DamageMode, const char*> names[] = {
      {DamageMode::fibre_tension, "fibre_tension"},
      {DamageMode::fibre_compression, "fibre_compression"},
      {DamageMode::matrix_tension, "matrix_tension"},
      {DamageMode::matrix_compression, "matrix_compression"},
      {DamageMode::delamination, "delamination"},
      {DamageMode::tsai_wu, "tsai_wu"},
      {DamageMode::max_stress, "max_stress"},
      {DamageMode::von_mises, "von_mises"},
      {DamageMode::max_principal, "max_principal"}};
  for (const auto& [mode, name] : names)
    if (mode == m)
      return name;
  return "unknown";
}

std::vector<DamageMode> damage_modes(const PlateParameters& p) {
  if (isotropic(p))
    return {DamageMode::von_mises, DamageMode::max_principal};
  std::vector<DamageMode> m = {DamageMode::fibre_tension, DamageMode::fibre_compression,
                               DamageMode::matrix_tension, DamageMode::matrix_compression};
  if (ply_angles(p).size() > 1)
    m.push_back(DamageMode::delamination);
  m.push_back(DamageMode::tsai_wu);
  m.push_back(DamageMode::max_stress);
  return m;
}

std::vector<DamageDepth> damage_depths(const PlateParameters& p) {
  const unsigned int n = static_cast<unsigned int>(ply_angles(p).size());
  const double t = p.thickness / n, inside = 1e-6 * t;
  std::vector<DamageDepth> d;
  for (unsigned int k = 0; k < n; ++k) {
    const double top = -t * k;
    d.push_back({top - inside, k, false});
    d.push_back({top - 0.5 * t, k, false});
    d.push_back({top - t + inside, k, false});
    if (k + 1 < n)
      d.push_back({top - t, k, true});
  }
  return d;
}

DamageMap damage_map(const PlateParameters& p, const std::vector<std::array<double, 2>>& columns,
                     const std::vector<std::vector<PlyStress>>& stress) {
  const std::vector<double> angles = ply_angles(p);
  const std::vector<DamageDepth> depths = damage_depths(p);
  if (stress.size() != columns.size())
    throw std::invalid_argument("damage_map: stresses for " + std::to_string(stress.size()) +
                                " columns, " + std::to_string(columns.size()) + " columns");
  DamageMap map;
  map.modes = damage_modes(p);
  map.columns = columns;
  std::vector<DamageMode> in_plies, at_interfaces;
  for (const DamageMode m : map.modes) {
    const bool interface = m == DamageMode::delamination;
    (interface ? at_interfaces : in_plies).push_back(m);
    map.layers.push_back(interface ? static_cast<unsigned int>(angles.size() - 1)
                                   : static_cast<unsigned int>(angles.size()));
    map.index.emplace_back(columns.size() * map.layers.back(), 0.0);
  }
  map.worst.resize(map.modes.size());
  // Each of the two kinds' modes by its place in the map.
  const auto places = [&](const std::vector<DamageMode>& kind) {
    std::vector<std::size_t> at;
    for (const DamageMode m : kind)
      at.push_back(std::find(map.modes.begin(), map.modes.end(), m) - map.modes.begin());
    return at;
  };
  const std::vector<std::size_t> ply_places = places(in_plies),
                                 interface_places = places(at_interfaces);
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (stress[c].size() != depths.size())
      throw std::invalid_argument("damage_map: a column without a stress at every depth");
    for (std::size_t d = 0; d < depths.size(); ++d) {
      const DamageDepth& at = depths[d];
      std::vector<Onset> onsets;
      if (at.interface) { // judged in the axes of both plies, the larger kept
        const auto above = ply_onsets(p, at_interfaces, stress[c][d], angles[at.layer]);
        const auto below = ply_onsets(p, at_interfaces, stress[c][d], angles[at.layer + 1]);
        for (std::size_t k = 0; k < above.size(); ++k)
          onsets.push_back(above[k].load_factor <= below[k].load_factor ? above[k] : below[k]);
      } else {
        onsets = ply_onsets(p, in_plies, stress[c][d], angles[at.layer]);
      }
      const std::vector<std::size_t>& place = at.interface ? interface_places : ply_places;
      for (std::size_t k = 0; k < place.size(); ++k) {
        const std::size_t m = place[k];
        double& cell = map.index[m][c * map.layers[m] + at.layer];
        cell = std::max(cell, onsets[k].index);
        if (nearer(onsets[k], map.worst[m]))
          map.worst[m] = {
              onsets[k].index, onsets[k].load_factor, columns[c][0], columns[c][1], at.z, at.layer};
      }
    }
  }
  return map;
}

void keep_larger(DamageMap& envelope, const DamageMap& now) {
  if (envelope.modes.empty()) {
    envelope = now;
    return;
  }
  if (envelope.modes != now.modes || envelope.columns != now.columns)
    throw std::invalid_argument("keep_larger: maps of other modes or columns");
  for (std::size_t m = 0; m < now.modes.size(); ++m) {
    for (std::size_t i = 0; i < now.index[m].size(); ++i)
      envelope.index[m][i] = std::max(envelope.index[m][i], now.index[m][i]);
    const Hotspot& h = now.worst[m];
    if (nearer({h.index, h.load_factor}, envelope.worst[m]))
      envelope.worst[m] = h;
  }
}

} // namespace softimpact::fem
