#include "coupling/load_map.h"

#include "coupling/window_average.h"

#include <cmath>
#include <iomanip>
#include <ostream>
#include <stdexcept>

namespace softimpact::coupling {

LoadMapParameters sized_for(LoadMapParameters p, double extent) {
  if (p.rings == 0)
    p.rings = static_cast<int>(std::ceil(2.0 * extent / p.ring_width));
  if (p.cells_per_side == 0)
    p.cells_per_side = static_cast<int>(std::ceil(4.0 * extent / p.cell));
  return p;
}

LoadMap::LoadMap(const LoadMapParameters& p, double window, double dt)
    : p_(p), window_(window), dt_(dt), per_window_(steps_per_window(window, dt)) {
  if (p.ring_width <= 0 || p.rings < 1 || p.cell <= 0 || p.cells_per_side < 1)
    throw std::invalid_argument("load map: ring width and cell size must be > 0, counts >= 1");
}

void LoadMap::deposit(std::size_t k, double x, double y, double load) {
  while (ring_impulse_.size() <= k) {
    ring_impulse_.emplace_back(p_.rings, 0.0);
    grid_impulse_.emplace_back(static_cast<std::size_t>(p_.cells_per_side) * p_.cells_per_side,
                               0.0);
  }
  const double half = 0.5 * p_.cell * p_.cells_per_side;
  const double dx = x - p_.centre_x, dy = y - p_.centre_y;
  if (!std::isfinite(dx) || !std::isfinite(dy) || !std::isfinite(load)) // never an index
    throw std::invalid_argument("load map: a load at a non-finite place or of non-finite size");
  // Compared as doubles before any cast: a grain flung far (a diverging run) stays in range.
  const double ring = std::hypot(dx, dy) / p_.ring_width;
  ring_impulse_[k][ring < p_.rings - 1 ? static_cast<int>(ring) : p_.rings - 1] += load;
  const double cx = std::floor((dx + half) / p_.cell), cy = std::floor((dy + half) / p_.cell);
  const double n = p_.cells_per_side;
  if (cx >= 0 && cy >= 0 && cx < n && cy < n)
    grid_impulse_[k][static_cast<std::size_t>(cy * n + cx)] += load;
}

// The windows of the force's rule (window_average.h): a force at a window's edge is half in
// each of the two windows.
void LoadMap::add(long step, const std::vector<ContactRecord>& contacts) {
  const std::size_t k = static_cast<std::size_t>(window_of_step(step, per_window_));
  for (std::size_t i = 0; i + 2 < carried_.size(); i += 3)
    deposit(k, carried_[i], carried_[i + 1], carried_[i + 2]);
  carried_.clear();
  const double weight = own_share(step, per_window_) * dt_;
  const bool carry = shares_with_next_window(step, per_window_);
  for (const ContactRecord& c : contacts) {
    deposit(k, c.x, c.y, -c.fz * weight); // impulse pressing the target down
    if (carry)
      carried_.insert(carried_.end(), {c.x, c.y, -c.fz * weight});
  }
}

void LoadMap::add_impulse(long step, double x, double y, double impulse) {
  deposit(static_cast<std::size_t>(window_of_step(step, per_window_)), x, y, impulse);
}

double LoadMap::window_force(std::size_t k) const {
  double s = 0;
  for (double v : ring_impulse_[k])
    s += v;
  return s / window_;
}

void LoadMap::write_rings_csv(std::ostream& out) const {
  out << "t,ring,r_inner,r_outer,force,pressure\n" << std::setprecision(10);
  for (std::size_t k = 0; k < windows(); ++k)
    for (int r = 0; r < p_.rings; ++r) {
      const double a = r * p_.ring_width, b = (r + 1) * p_.ring_width;
      const double f = ring_force(k, r);
      out << (k + 1) * window_ << ',' << r << ',' << a << ',' << b << ',' << f << ','
          << f / (M_PI * (b * b - a * a)) << '\n';
    }
}

void LoadMap::write_grid_csv(std::ostream& out) const {
  out << "t,ix,iy,x,y,force\n" << std::setprecision(10);
  const double half = 0.5 * p_.cell * p_.cells_per_side;
  for (std::size_t k = 0; k < windows(); ++k) {
    if (window_force(k) == 0)
      continue;
    for (int iy = 0; iy < p_.cells_per_side; ++iy)
      for (int ix = 0; ix < p_.cells_per_side; ++ix)
        out << (k + 1) * window_ << ',' << ix << ',' << iy << ','
            << p_.centre_x - half + (ix + 0.5) * p_.cell << ','
            << p_.centre_y - half + (iy + 0.5) * p_.cell << ',' << cell_force(k, ix, iy) << '\n';
  }
}

void LoadMap::write_grid_vtu(std::ostream& out, std::size_t k, const dem::VtuFrame& f) const {
  const int n = p_.cells_per_side;
  const double half = 0.5 * n * p_.cell;
  const std::size_t points = static_cast<std::size_t>(n + 1) * (n + 1), cells = std::size_t(n) * n;
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "<UnstructuredGrid>\n<Piece NumberOfPoints=\""
      << points << "\" NumberOfCells=\"" << cells << "\">\n<Points>\n"
      << "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n"
      << std::setprecision(10);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      out << (p_.centre_x - half + i * p_.cell) * f.length + f.x0 << ' '
          << (p_.centre_y - half + j * p_.cell) * f.length + f.y0 << " 0\n";
  out << "</DataArray>\n</Points>\n<Cells>\n"
         "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      out << a << ' ' << a + 1 << ' ' << a + n + 2 << ' ' << a + n + 1 << '\n';
    }
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < cells; ++c)
    out << 4 * (c + 1) << '\n';
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < cells; ++c)
    out << "9\n";
  out << "</DataArray>\n</Cells>\n<CellData Scalars=\"pressure\">\n"
         "<DataArray type=\"Float64\" Name=\"pressure\" format=\"ascii\">\n";
  const double area = p_.cell * p_.cell;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      out << cell_force(k, i, j) / area * f.force / (f.length * f.length) << '\n';
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"force\" format=\"ascii\">\n";
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      out << cell_force(k, i, j) * f.force << '\n';
  out << "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

} // namespace softimpact::coupling
