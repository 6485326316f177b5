#include "coupling/plate_damage.h"

#include "dem/io.h"
#include "fem/plate_model.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace softimpact::coupling {

namespace {

// A cell of the top face [m]: its corners and its centre, the column's place.
struct FaceCell {
  double x0, x1, y0, y1;
  std::array<double, 2> centre() const { return {{0.5 * (x0 + x1), 0.5 * (y0 + y1)}}; }
};

// The cells of the top face whose centre lies within reach of the origin, or the nearest one.
std::vector<FaceCell> cells_near(const std::vector<double>& xv, const std::vector<double>& yv,
                                 std::array<double, 2> origin, double reach) {
  std::vector<FaceCell> inside, all;
  const auto distance = [&](const FaceCell& c) {
    return std::hypot(c.centre()[0] - origin[0], c.centre()[1] - origin[1]);
  };
  for (std::size_t j = 0; j + 1 < yv.size(); ++j)
    for (std::size_t i = 0; i + 1 < xv.size(); ++i) {
      all.push_back({xv[i], xv[i + 1], yv[j], yv[j + 1]});
      if (distance(all.back()) <= reach)
        inside.push_back(all.back());
    }
  if (!inside.empty())
    return inside;
  return {*std::min_element(all.begin(), all.end(), [&](const FaceCell& a, const FaceCell& b) {
    return distance(a) < distance(b);
  })};
}

std::vector<std::array<double, 2>> centres(const std::vector<FaceCell>& cells) {
  std::vector<std::array<double, 2>> c;
  for (const FaceCell& f : cells)
    c.push_back(f.centre());
  return c;
}

class PlateDamageWatch final : public DamageWatch {
public:
  PlateDamageWatch(const fem::PlateParameters& p, const std::vector<double>& xv,
                   const std::vector<double>& yv, std::array<double, 2> origin, double reach,
                   DamageIndices indices, std::function<std::string()> remark)
      : parameters_(p), indices_(std::move(indices)), remark_(std::move(remark)), origin_(origin),
        cells_(cells_near(xv, yv, origin, reach)), columns_(centres(cells_)),
        modes_(fem::damage_modes(p)) {}

  void take(std::size_t window, double t) override {
    const auto start = std::chrono::steady_clock::now();
    latest_ = indices_(columns_);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    windows_.push_back(window);
    times_.push_back(t);
    rows_.push_back(latest_.worst);
    fem::keep_larger(envelope_, latest_);
  }

  void write(const std::string& dir, const std::string& prefix,
             const std::vector<double>& window_force) const override {
    dem::write_atomically(dir + "/" + prefix + "damage.csv",
                          [&](std::ostream& o) { write_windows(o, window_force); });
    dem::write_atomically(dir + "/" + prefix + "onset.csv",
                          [&](std::ostream& o) { write_onsets(o, window_force); });
    dem::write_atomically(dir + "/" + prefix + "damage_map.csv",
                          [&](std::ostream& o) { write_envelope(o); });
  }

  std::vector<std::string> write_vtu(const std::string& dir, const std::string& plies,
                                     const std::string& interfaces_file) const override {
    if (latest_.modes.empty())
      return {};
    std::vector<std::string> files;
    for (const bool interfaces : {false, true}) {
      const std::string& name = interfaces ? interfaces_file : plies;
      if (!layer_cells(interfaces, [](const FaceCell&, double, double) {}))
        continue; // no interface in a single ply or an isotropic plate
      dem::write_atomically(dir + "/" + name, [&](std::ostream& o) { cells_vtu(o, interfaces); });
      files.push_back(name);
    }
    return files;
  }

  std::string summary(const std::vector<double>& window_force) const override {
    std::ostringstream o;
    o << std::setprecision(3) << "  " << columns_.size() << " columns, " << rows_.size()
      << " windows, " << seconds_ << " s of the run\n";
    if (remark_)
      o << remark_();
    for (std::size_t m = 0; m < modes_.size(); ++m) {
      const std::size_t k = first_onset(m);
      o << "  " << std::left << std::setw(19) << fem::mode_name(modes_[m]) << std::right;
      if (k == none) {
        o << "no onset (load factor " << nearest(m).load_factor << " at its nearest)\n";
        continue;
      }
      const fem::Hotspot& h = rows_[k][m];
      o << "onset at t = " << times_[k] * 1e6 << " us, F = " << force_of(k, window_force) << " N, "
        << place(h, modes_[m]) << '\n';
    }
    return o.str();
  }

  void save_state(dem::StateWriter& w) const override {
    w.section("damage");
    w.put(windows_);
    w.put(times_);
    for (const auto& row : rows_)
      for (const fem::Hotspot& h : row)
        put(w, h);
    w.put<std::uint8_t>(!envelope_.modes.empty());
    if (envelope_.modes.empty())
      return;
    for (const auto& index : envelope_.index)
      w.put(index);
    for (const fem::Hotspot& h : envelope_.worst)
      put(w, h);
  }

  void restore_state(dem::StateReader& r) override {
    r.section("damage");
    r.get(windows_);
    r.get(times_);
    if (times_.size() != windows_.size())
      throw dem::StateError("its damage windows do not match");
    rows_.assign(times_.size(), std::vector<fem::Hotspot>(modes_.size()));
    for (auto& row : rows_)
      for (fem::Hotspot& h : row)
        h = get(r);
    envelope_ = fem::DamageMap{};
    if (r.get<std::uint8_t>() == 0)
      return;
    envelope_ = empty_map();
    for (std::size_t m = 0; m < modes_.size(); ++m) {
      r.get(envelope_.index[m]);
      if (envelope_.index[m].size() != columns_.size() * envelope_.layers[m])
        throw dem::StateError("its damage map is of another plate");
    }
    for (fem::Hotspot& h : envelope_.worst)
      h = get(r);
  }

private:
  static constexpr std::size_t none = static_cast<std::size_t>(-1);

  std::size_t first_onset(std::size_t m) const {
    for (std::size_t k = 0; k < rows_.size(); ++k)
      if (rows_[k][m].load_factor <= 1)
        return k;
    return none;
  }
  fem::Hotspot nearest(std::size_t m) const {
    fem::Hotspot h;
    for (const auto& row : rows_)
      if (row[m].load_factor < h.load_factor)
        h = row[m];
    return h;
  }
  double force_of(std::size_t k, const std::vector<double>& window_force) const {
    return windows_[k] < window_force.size() ? window_force[windows_[k]] : std::nan("");
  }
  // Where, from the impact point, and in which ply (1 = the top) or interface.
  std::string place(const fem::Hotspot& h, fem::DamageMode m) const {
    std::ostringstream o;
    o << std::setprecision(3) << "at (" << (h.x - origin_[0]) * 1e3 << ", "
      << (h.y - origin_[1]) * 1e3 << ") mm from the impact point, ";
    if (m == fem::DamageMode::delamination)
      o << "interface " << h.layer + 1 << '/' << h.layer + 2;
    else
      o << "ply " << h.layer + 1;
    o << " (z = " << h.z * 1e3 << " mm)";
    return o.str();
  }
  static void put(dem::StateWriter& w, const fem::Hotspot& h) {
    for (const double v : {h.index, h.load_factor, h.x, h.y, h.z})
      w.put(v);
    w.put<std::uint32_t>(h.layer);
  }
  static fem::Hotspot get(dem::StateReader& r) {
    fem::Hotspot h;
    for (double* v : {&h.index, &h.load_factor, &h.x, &h.y, &h.z})
      r.get(*v);
    h.layer = r.get<std::uint32_t>();
    return h;
  }
  // The map of no stress: its modes and layers, every index 0.
  fem::DamageMap empty_map() const {
    std::vector<std::vector<fem::PlyStress>> zero(
        columns_.size(), std::vector<fem::PlyStress>(fem::damage_depths(parameters_).size()));
    return fem::damage_map(parameters_, columns_, zero);
  }

  void write_windows(std::ostream& o, const std::vector<double>& window_force) const {
    o << "window,t_s,F_N";
    for (const fem::DamageMode m : modes_) {
      const std::string n = fem::mode_name(m);
      o << ',' << n << "_index," << n << "_load_factor," << n << "_ply," << n << "_x_m," << n
        << "_y_m," << n << "_z_m";
    }
    o << '\n' << std::setprecision(8);
    for (std::size_t k = 0; k < rows_.size(); ++k) {
      o << windows_[k] << ',' << times_[k] << ',' << force_of(k, window_force);
      for (const fem::Hotspot& h : rows_[k])
        o << ',' << h.index << ',' << h.load_factor << ',' << h.layer + 1 << ',' << h.x - origin_[0]
          << ',' << h.y - origin_[1] << ',' << h.z;
      o << '\n';
    }
  }

  void write_onsets(std::ostream& o, const std::vector<double>& window_force) const {
    o << "mode,onset,window,t_s,F_N,x_m,y_m,z_m,ply,index,smallest_load_factor\n"
      << std::setprecision(8);
    for (std::size_t m = 0; m < modes_.size(); ++m) {
      const std::size_t k = first_onset(m);
      const fem::Hotspot n = nearest(m);
      o << fem::mode_name(modes_[m]) << ',';
      if (k == none) {
        o << "no,,,,,,,,," << n.load_factor << '\n';
        continue;
      }
      const fem::Hotspot& h = rows_[k][m];
      o << "yes," << windows_[k] << ',' << times_[k] << ',' << force_of(k, window_force) << ','
        << h.x - origin_[0] << ',' << h.y - origin_[1] << ',' << h.z << ',' << h.layer + 1 << ','
        << h.index << ',' << n.load_factor << '\n';
    }
  }

  // The envelope over the run, a row per mode, ply (or interface) and column.
  void write_envelope(std::ostream& o) const {
    o << "mode,ply,x_m,y_m,index\n" << std::setprecision(8);
    for (std::size_t m = 0; m < envelope_.modes.size(); ++m)
      for (unsigned int layer = 0; layer < envelope_.layers[m]; ++layer)
        for (std::size_t c = 0; c < columns_.size(); ++c)
          o << fem::mode_name(envelope_.modes[m]) << ',' << layer + 1 << ','
            << columns_[c][0] - origin_[0] << ',' << columns_[c][1] - origin_[1] << ','
            << envelope_.index[m][c * envelope_.layers[m] + layer] << '\n';
  }

  // Each ParaView cell of a kind (plies: z from z0 to z1; interfaces: z0 = z1), column by
  // column, layer by layer within a column; the count.
  template <class Cell> std::size_t layer_cells(bool interfaces, Cell&& cell) const {
    const std::size_t mode = interfaces ? delamination_mode() : ply_mode();
    if (mode == none)
      return 0;
    const unsigned int layers = latest_.layers[mode];
    const double t = parameters_.thickness / (interfaces ? layers + 1 : layers);
    for (const FaceCell& c : cells_)
      for (unsigned int l = 0; l < layers; ++l)
        cell(c, -t * (l + 1), interfaces ? -t * (l + 1) : -t * l);
    return cells_.size() * layers;
  }
  std::size_t delamination_mode() const {
    for (std::size_t m = 0; m < modes_.size(); ++m)
      if (modes_[m] == fem::DamageMode::delamination)
        return m;
    return none;
  }
  std::size_t ply_mode() const {
    for (std::size_t m = 0; m < modes_.size(); ++m)
      if (modes_[m] != fem::DamageMode::delamination)
        return m;
    return none;
  }

  // An unstructured grid of the kind's cells, with each mode's index of the latest window and
  // its envelope as cell data (the plate's frame, m).
  void cells_vtu(std::ostream& o, bool interfaces) const {
    const std::size_t n = layer_cells(interfaces, [](const FaceCell&, double, double) {});
    const int corners = interfaces ? 4 : 8;
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\""
      << n * corners << "\" NumberOfCells=\"" << n << "\">\n<Points>\n"
      << "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n"
      << std::setprecision(10);
    layer_cells(interfaces, [&](const FaceCell& c, double z0, double z1) {
      for (const double z : {z0, z1}) {
        o << c.x0 << ' ' << c.y0 << ' ' << z << '\n'
          << c.x1 << ' ' << c.y0 << ' ' << z << '\n'
          << c.x1 << ' ' << c.y1 << ' ' << z << '\n'
          << c.x0 << ' ' << c.y1 << ' ' << z << '\n';
        if (interfaces)
          break;
      }
    });
    o << "</DataArray>\n</Points>\n<Cells>\n"
         "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (std::size_t p = 0; p < n * corners; ++p)
      o << p << ((p + 1) % corners ? ' ' : '\n');
    o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t c = 0; c < n; ++c)
      o << corners * (c + 1) << '\n';
    o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::size_t c = 0; c < n; ++c)
      o << (interfaces ? 9 : 12) << '\n';
    o << "</DataArray>\n</Cells>\n<CellData>\n";
    for (std::size_t m = 0; m < modes_.size(); ++m) {
      if ((modes_[m] == fem::DamageMode::delamination) != interfaces)
        continue;
      for (const fem::DamageMap* map : {&latest_, &envelope_}) {
        o << "<DataArray type=\"Float64\" Name=\"" << fem::mode_name(modes_[m])
          << (map == &envelope_ ? "_envelope" : "") << "\" format=\"ascii\">\n";
        for (const double v : map->index[m]) // column by column, layer by layer
          o << v << '\n';
        o << "</DataArray>\n";
      }
    }
    o << "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  }

  fem::PlateParameters parameters_;
  DamageIndices indices_;
  std::function<std::string()> remark_;
  std::array<double, 2> origin_;
  std::vector<FaceCell> cells_;
  std::vector<std::array<double, 2>> columns_;
  std::vector<fem::DamageMode> modes_;
  std::vector<std::size_t> windows_;
  std::vector<double> times_;
  std::vector<std::vector<fem::Hotspot>> rows_; // per window taken, per mode
  fem::DamageMap envelope_, latest_;            // the latest: of the last window taken (not saved)
  double seconds_ = 0; // spent in take(), this process (not saved: a wall time)
};

} // namespace

std::vector<std::array<double, 2>> damage_columns(const std::vector<double>& xv,
                                                  const std::vector<double>& yv,
                                                  std::array<double, 2> origin, double reach) {
  return centres(cells_near(xv, yv, origin, reach));
}

std::unique_ptr<DamageWatch>
damage_watch(const fem::PlateParameters& p, const std::vector<double>& xv,
             const std::vector<double>& yv, std::array<double, 2> origin, double reach,
             DamageIndices indices, std::function<std::string()> remark) {
  return std::make_unique<PlateDamageWatch>(p, xv, yv, origin, reach, std::move(indices),
                                            std::move(remark));
}

std::unique_ptr<DamageWatch> plate_damage_watch(const fem::PlateModel& plate,
                                                std::array<double, 2> origin, double reach) {
  return damage_watch(
      plate.parameters(), plate.top_x_vertices(), plate.top_y_vertices(), origin, reach,
      [&plate](const std::vector<std::array<double, 2>>& columns) {
        return plate.damage_at(columns);
      },
      nullptr);
}

} // namespace softimpact::coupling
