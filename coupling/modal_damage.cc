#include "coupling/modal_damage.h"

#include "coupling/interface_mesh.h"
#include "coupling/plate_damage.h"
#include "coupling/reduction_cache.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace softimpact::coupling {

namespace {

// Bumped whenever the plate, its modes, the recovery or the layout below change what a key
// gives.
constexpr dem::FileFormat basis_format{"modal stress basis", 1};

// A basis on disk: its five sizes, then its numbers as doubles (the nodes too, which are whole
// and below the face's count: checked when read back, as every size is against the body).
class BasisBytes {
public:
  static std::string of(const fem::ModalStressBasis& b) {
    std::string bytes;
    const std::uint64_t sizes[5] = {b.omega.size(), b.shape.empty() ? 0 : b.shape[0].size(),
                                    b.columns.size(), b.depths, b.nodes.size()};
    bytes.append(reinterpret_cast<const char*>(sizes), sizeof sizes);
    const auto put = [&](const double* v, std::size_t n) {
      bytes.append(reinterpret_cast<const char*>(v), n * sizeof(double));
    };
    put(b.omega.data(), b.omega.size());
    for (const auto& s : b.shape)
      put(s.data(), s.size());
    for (const auto& c : b.columns)
      put(c.data(), 2);
    for (const std::size_t j : b.nodes) {
      const double v = static_cast<double>(j);
      put(&v, 1);
    }
    for (const auto* set : {&b.mode, &b.residual})
      for (const auto& stress : *set)
        put(stress.data()->data(), 6 * stress.size());
    return bytes;
  }

  // False unless the sizes account for the body, before anything is allocated from them.
  static bool read(const std::string& body, fem::ModalStressBasis& b) {
    std::uint64_t sizes[5];
    if (body.size() < sizeof sizes)
      return false;
    std::memcpy(sizes, body.data(), sizeof sizes);
    for (std::size_t k = 0; k < 5; ++k) // a reach may hold no node, never no column
      if (sizes[k] < (k == 4 ? 0u : 1u) || sizes[k] > 100000)
        return false;
    const std::uint64_t modes = sizes[0], face = sizes[1], columns = sizes[2], depths = sizes[3],
                        nodes = sizes[4];
    const std::uint64_t count =
        modes * (1 + face) + 2 * columns + nodes + (modes + nodes) * columns * depths * 6;
    if (body.size() != sizeof sizes + count * sizeof(double))
      return false;
    std::size_t at = sizeof sizes;
    const auto get = [&](double* v, std::size_t n) {
      std::memcpy(v, body.data() + at, n * sizeof(double));
      at += n * sizeof(double);
    };
    b.omega.resize(modes);
    get(b.omega.data(), modes);
    b.shape.assign(modes, std::vector<double>(face));
    for (auto& s : b.shape)
      get(s.data(), face);
    b.columns.resize(columns);
    for (auto& c : b.columns)
      get(c.data(), 2);
    b.depths = depths;
    b.nodes.resize(nodes);
    for (std::size_t& j : b.nodes) {
      double v;
      get(&v, 1);
      if (!(v >= 0 && v < static_cast<double>(face) && v == std::floor(v)))
        return false; // not a node of the face
      j = static_cast<std::size_t>(v);
    }
    b.mode.assign(modes, std::vector<fem::PlyStress>(columns * depths));
    b.residual.assign(nodes, std::vector<fem::PlyStress>(columns * depths));
    for (auto* set : {&b.mode, &b.residual})
      for (auto& stress : *set)
        get(stress.data()->data(), 6 * stress.size());
    return true;
  }
};

// The plate's text alone would give a file of other columns or nodes: they are in the key.
std::string basis_key(const std::string& plate_text,
                      const std::vector<std::array<double, 2>>& columns,
                      const std::vector<std::size_t>& nodes) {
  std::ostringstream o;
  o << reduction_key(plate_text) << " columns" << std::setprecision(17);
  for (const auto& c : columns)
    o << ' ' << c[0] << ' ' << c[1];
  o << " nodes";
  for (const std::size_t j : nodes)
    o << ' ' << j;
  return o.str();
}

} // namespace

fem::ModalStressBasis modal_stress_basis(const ModalDamagePlate& plate, const ModalPlate& body,
                                         const std::vector<std::array<double, 2>>& columns,
                                         const std::vector<std::size_t>& nodes, std::string& note) {
  fem::ModalStressBasis b;
  std::string why;
  bool made = false;
  // A basis whose modes are not the rung's (its reduction made anew since, on other ranks) is
  // made anew too, as a damaged file is.
  obtain_cached(
      plate.cache_directory, "modal-stress", basis_format, basis_key(plate.text, columns, nodes),
      [&](const std::string& bytes) {
        return BasisBytes::read(bytes, b) && same_modes(b, body, why);
      },
      [&] {
        fem::PlateModel model(plate.parameters);
        b = model.modal_stress_basis(plate.parameters.frequency_cutoff, columns, nodes);
        made = true;
        return BasisBytes::of(b);
      },
      note);
  if (made && !same_modes(b, body, why))
    throw std::runtime_error(why);
  return b;
}

namespace {

// The face's load on nodes outside the basis's, whose residual answer is left out (the modes
// take all of it), summed window by window beside the whole load: their ratio is the share of
// the windows' load.
struct LoadOutside {
  double outside = 0, all = 0;
  std::vector<char> inside;
  void add(const fem::ModalStressBasis& b, const std::vector<double>& load) {
    if (inside.size() != load.size()) {
      inside.assign(load.size(), 0);
      for (const std::size_t j : b.nodes)
        if (j < inside.size())
          inside[j] = 1;
    }
    for (std::size_t j = 0; j < load.size(); ++j) {
      all += std::abs(load[j]);
      outside += inside[j] ? 0.0 : std::abs(load[j]);
    }
  }
};

} // namespace

std::vector<std::size_t> face_nodes_within(const std::vector<double>& xv,
                                           const std::vector<double>& yv,
                                           std::array<double, 2> origin, double reach) {
  const InterfaceMesh face(xv, yv);
  std::vector<std::size_t> within;
  for (std::size_t k = 0; k < face.size(); ++k)
    if (std::hypot(face.node_x(k) - origin[0], face.node_y(k) - origin[1]) <= reach)
      within.push_back(k);
  return within;
}

std::vector<std::vector<fem::PlyStress>> modal_stresses(const fem::ModalStressBasis& b,
                                                        const std::vector<double>& q,
                                                        const std::vector<double>& load) {
  if (q.size() != b.mode.size())
    throw std::invalid_argument("modal_stresses: one coordinate per mode of the basis");
  const std::size_t points = b.columns.size() * b.depths;
  std::vector<fem::PlyStress> sum(points, fem::PlyStress{});
  const auto add = [&](double weight, const std::vector<fem::PlyStress>& stress) {
    if (weight == 0.0)
      return;
    for (std::size_t p = 0; p < points; ++p)
      for (int k = 0; k < 6; ++k)
        sum[p][k] += weight * stress[p][k];
  };
  for (std::size_t m = 0; m < q.size(); ++m)
    add(q[m], b.mode[m]);
  for (std::size_t k = 0; k < b.nodes.size(); ++k)
    add(b.nodes[k] < load.size() ? load[b.nodes[k]] : 0.0, b.residual[k]);
  std::vector<std::vector<fem::PlyStress>> by_column(b.columns.size());
  for (std::size_t c = 0; c < b.columns.size(); ++c)
    by_column[c].assign(sum.begin() + c * b.depths, sum.begin() + (c + 1) * b.depths);
  return by_column;
}

bool same_modes(fem::ModalStressBasis& b, const ModalPlate& body, std::string& why) {
  std::ostringstream o;
  if (b.omega.size() != body.modes() || b.shape.size() != b.omega.size()) {
    o << "the modal stress basis has " << b.omega.size() << " modes where the modal rung has "
      << body.modes();
    why = o.str();
    return false;
  }
  const std::size_t n = body.interface().size();
  for (std::size_t m = 0; m < b.omega.size(); ++m) {
    // Mass-normalised modes: the same mode is the same shape up to its sign.
    double dot = 0, own = 0, off = 0;
    const std::vector<double>& s = b.shape[m];
    for (std::size_t i = 0; i < n && s.size() == n; ++i) {
      dot += s[i] * body.shape(m, i);
      own += body.shape(m, i) * body.shape(m, i);
    }
    const double c = dot / own;
    for (std::size_t i = 0; i < n && s.size() == n; ++i)
      off += std::pow(s[i] - c * body.shape(m, i), 2);
    // Written so that a NaN (no shape, another face) fails every test.
    if (!(s.size() == n && std::abs(b.omega[m] - body.omega(m)) <= 1e-6 * body.omega(m) &&
          std::abs(std::abs(c) - 1) <= 1e-5 && off <= 1e-10 * own)) {
      o << "the modal stress basis's mode " << m + 1 << " (" << b.omega[m] / (2 * M_PI)
        << " Hz) is not the modal rung's (" << body.omega(m) / (2 * M_PI)
        << " Hz) up to its sign: a pair of modes of one frequency turned in their plane, or "
           "another plate";
      why = o.str();
      return false;
    }
    if (c > 0)
      continue;
    for (double& v : b.shape[m])
      v = -v;
    for (fem::PlyStress& stress : b.mode[m])
      for (double& v : stress)
        v = -v;
  }
  return true;
}

void match_modes(fem::ModalStressBasis& b, const ModalPlate& body) {
  std::string why;
  if (!same_modes(b, body, why))
    throw std::runtime_error(why);
}

std::unique_ptr<DamageWatch> modal_damage_watch(const ModalDamagePlate& plate,
                                                const ModalPlate& body, double reach) {
  const auto columns = damage_columns(plate.x_vertices, plate.y_vertices, plate.origin, reach);
  const auto nodes = face_nodes_within(plate.x_vertices, plate.y_vertices, plate.origin, reach);
  std::string note;
  auto basis = std::make_shared<fem::ModalStressBasis>(
      modal_stress_basis(plate, body, columns, nodes, note));
  auto outside = std::make_shared<LoadOutside>();
  const fem::PlateParameters p = plate.parameters;
  auto indices = [basis, outside, p, &body](const std::vector<std::array<double, 2>>& c) {
    if (c != basis->columns)
      throw std::logic_error("modal damage watch: columns other than its basis's");
    outside->add(*basis, body.relaxed_load());
    return fem::damage_map(p, c, modal_stresses(*basis, body.coordinates(), body.relaxed_load()));
  };
  std::ostringstream what;
  what << "  the modal rung's stresses: " << basis->omega.size()
       << " modes and the residual flexibility's answers to the " << nodes.size()
       << " face nodes within " << reach * 1e3 << " mm (a basis " << note << ")\n";
  auto remark = [outside, text = what.str()] {
    std::ostringstream o;
    o << text;
    if (outside->outside > 1e-4 * outside->all) // a share that could move an index
      o << std::setprecision(3) << "  " << 100 * outside->outside / outside->all
        << " % of the load at the windows' ends fell beyond them: its residual answer is left "
           "out of the indices (the modes take all of it)\n";
    return o.str();
  };
  return damage_watch(p, plate.x_vertices, plate.y_vertices, plate.origin, reach,
                      std::move(indices), std::move(remark));
}

} // namespace softimpact::coupling
