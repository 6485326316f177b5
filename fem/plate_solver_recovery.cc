// The transverse stresses through the thickness, recovered from the in-plane ones by the
// equilibrium equations, as the laminate literature does: the displacement-based transverse
// shears of a thin plate are a small difference of large terms (v,z + w,y) and come out 10 to
// 20 % off at a/h = 10 to 20 on Pagano's laminate, while the in-plane stresses are within
// 0.6 % (docs/damage.md). With no body force and no inertia,
//   txz(z) = -int_{-h}^{z} (sxx,x + txy,y) ds,   tyz(z) = -int_{-h}^{z} (txy,x + syy,y) ds,
//   szz(z) = -int_{-h}^{z} (txz,x + tyz,y) ds = int_{-h}^{z} (z - s)(sxx,xx + 2 txy,xy + syy,yy)
//   ds,
// from the bottom face, which carries no traction. The in-plane derivatives are those of a
// least-squares fit of the displacement-based in-plane stress at the 2 x 2 Gauss points (where
// Q2 gradients are most accurate) of the cells nearest the column.
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/lac/full_matrix.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "fem/plate_solver.h"

namespace softimpact::fem {
using namespace dealii;

namespace {

// The fit: polynomials of degree 4 in the plane over the 5 x 5 cells nearest the column (a
// smaller patch or degree follows the stresses' curvature less well: 3 x 3 cells of degree 3
// gave tyz 3 % low on Pagano's S = 20 where this gives 1.3 %), of lower degree along an axis
// with fewer cells than that.
constexpr unsigned int patch_cells = 5;
constexpr unsigned int fit_degree = 4;

struct Monomial {
  unsigned int px, py;
};

std::vector<Monomial> fit_terms(unsigned int cells_x, unsigned int cells_y) {
  std::vector<Monomial> terms;
  for (unsigned int total = 0; total <= fit_degree; ++total)
    for (unsigned int px = 0; px <= total; ++px)
      if (px < 2 * cells_x && total - px < 2 * cells_y)
        terms.push_back({px, total - px});
  return terms;
}

// The abscissa of Gauss point a (0 or 1) of cell i along an axis with vertices v.
double gauss_abscissa(const std::vector<double>& v, unsigned int i, unsigned int a) {
  const double offset = 0.5 / std::sqrt(3.0);
  return v[i] + (v[i + 1] - v[i]) * (a == 0 ? 0.5 - offset : 0.5 + offset);
}

// The patch's cells along an axis with vertices v, [first, first + count): the cells whose
// centres lie within patch_cells / 2 cells of c (counted in cells, so graded meshes alike),
// shifted inwards at the plate's edges. A column at a cell's centre gets patch_cells cells, one
// on a vertex one more, as many on each side: a plate turned over gives the same fit.
struct PatchCells {
  unsigned int first, count;
};
PatchCells patch_cells_along(const std::vector<double>& v, double c) {
  const unsigned int n = static_cast<unsigned int>(v.size() - 1);
  const auto it = std::upper_bound(v.begin(), v.end(), c);
  const unsigned int cell = static_cast<unsigned int>(
      std::clamp<long>(static_cast<long>(it - v.begin()) - 1, 0, static_cast<long>(n) - 1));
  // c in cell units: cell i spans [i, i + 1].
  const double s = cell + std::clamp((c - v[cell]) / (v[cell + 1] - v[cell]), 0.0, 1.0);
  const double half = 0.5 * patch_cells + 1e-9;
  const long lo = static_cast<long>(std::ceil(s - half - 0.5)),
             hi = static_cast<long>(std::floor(s + half - 0.5));
  const unsigned int count = std::min<unsigned int>(n, static_cast<unsigned int>(hi - lo + 1));
  const long first = std::clamp<long>(lo, 0, static_cast<long>(n - count));
  return {static_cast<unsigned int>(first), count};
}

// The weights that turn the samples into the fit's derivatives at the column.
struct DerivativeWeights {
  std::vector<unsigned int> samples; // indices into the unique sample list
  std::vector<double> dx, dy, dxx, dxy, dyy;
};

DerivativeWeights fit_weights(const std::vector<std::array<double, 2>>& positions,
                              const std::vector<unsigned int>& samples, double x0, double y0,
                              double hx, double hy, const std::vector<Monomial>& terms) {
  const unsigned int m = static_cast<unsigned int>(samples.size()),
                     n = static_cast<unsigned int>(terms.size());
  FullMatrix<double> a(m, n);
  for (unsigned int k = 0; k < m; ++k) {
    const auto& p = positions[samples[k]];
    const double x = (p[0] - x0) / hx, y = (p[1] - y0) / hy;
    for (unsigned int t = 0; t < n; ++t)
      a(k, t) = std::pow(x, terms[t].px) * std::pow(y, terms[t].py);
  }
  FullMatrix<double> normal(n, n), inverse(n, n);
  a.Tmmult(normal, a);
  inverse.invert(normal);
  FullMatrix<double> fit(n, m); // coefficients = fit * samples
  inverse.mTmult(fit, a);
  // The derivative of x^px y^py at the column: nonzero for one term each.
  const auto weights_of = [&](unsigned int px, unsigned int py, double scale) {
    std::vector<double> w(m, 0.0);
    for (unsigned int t = 0; t < n; ++t)
      if (terms[t].px == px && terms[t].py == py)
        for (unsigned int k = 0; k < m; ++k)
          w[k] = scale * fit(t, k);
    return w;
  };
  return {samples,
          weights_of(1, 0, 1 / hx),
          weights_of(0, 1, 1 / hy),
          weights_of(2, 0, 2 / (hx * hx)),
          weights_of(1, 1, 1 / (hx * hy)),
          weights_of(0, 2, 2 / (hy * hy))};
}

// Breakpoints of the integration through the thickness: element layers, ply interfaces and the
// asked depths, so that each interval lies in one element layer and one ply.
std::vector<double> breakpoints(std::vector<double> z, double thickness) {
  std::sort(z.begin(), z.end());
  const double tol = 1e-12 * thickness;
  std::vector<double> unique;
  for (const double v : z)
    if (unique.empty() || v - unique.back() > tol)
      unique.push_back(v);
  return unique;
}

} // namespace

std::vector<std::vector<SymmetricTensor<2, dim>>>
PlateSolver::recovered_stress_at(const std::vector<std::array<double, 2>>& columns,
                                 const std::vector<double>& depths) const {
  const double h = prm_.thickness;
  for (const double z : depths)
    if (!(z >= -h * (1 + 1e-12) && z <= h * 1e-12))
      throw std::invalid_argument("recovered_stress_at: a depth outside the plate");
  std::vector<double> cuts = layer_z_;
  cuts.insert(cuts.end(), group_bottom_.begin(), group_bottom_.end());
  for (const double z : depths)
    cuts.push_back(std::clamp(z, -h, 0.0));
  const std::vector<double> z_cut = breakpoints(cuts, h);
  const QGauss<1> gauss(3);
  std::vector<double> zq, wq; // Gauss points of every interval, bottom to top
  for (std::size_t k = 0; k + 1 < z_cut.size(); ++k)
    for (unsigned int q = 0; q < gauss.size(); ++q) {
      zq.push_back(z_cut[k] + (z_cut[k + 1] - z_cut[k]) * gauss.point(q)[0]);
      wq.push_back((z_cut[k + 1] - z_cut[k]) * gauss.weight(q));
    }

  // The samples of all columns, each in-plane position once.
  const std::vector<double>&xv = top_xv_, &yv = top_yv_;
  std::map<std::pair<unsigned int, unsigned int>, unsigned int> sample_index;
  std::vector<std::array<double, 2>> positions;
  std::vector<DerivativeWeights> weights;
  for (const auto& c : columns) {
    const PatchCells px = patch_cells_along(xv, c[0]), py = patch_cells_along(yv, c[1]);
    const unsigned int i0 = px.first, ni = px.count, j0 = py.first, nj = py.count;
    std::vector<unsigned int> samples;
    for (unsigned int j = 2 * j0; j < 2 * (j0 + nj); ++j)
      for (unsigned int i = 2 * i0; i < 2 * (i0 + ni); ++i) {
        const auto [it, fresh] = sample_index.try_emplace({i, j}, positions.size());
        if (fresh)
          positions.push_back(
              {{gauss_abscissa(xv, i / 2, i % 2), gauss_abscissa(yv, j / 2, j % 2)}});
        samples.push_back(it->second);
      }
    const double hx = (xv[i0 + ni] - xv[i0]) / ni, hy = (yv[j0 + nj] - yv[j0]) / nj;
    weights.push_back(fit_weights(positions, samples, c[0], c[1], hx, hy, fit_terms(ni, nj)));
  }

  // One evaluation: the samples at every Gauss depth, then the columns at the asked depths.
  std::vector<Point3> points;
  points.reserve(positions.size() * zq.size() + columns.size() * depths.size());
  for (const auto& p : positions)
    for (const double z : zq)
      points.emplace_back(p[0], p[1], z);
  for (const auto& c : columns)
    for (const double z : depths)
      points.emplace_back(c[0], c[1], std::clamp(z, -h, 0.0));
  const auto s = stress_at(points);
  const auto sample = [&](unsigned int position, std::size_t q) -> const SymmetricTensor<2, dim>& {
    return s[position * zq.size() + q];
  };

  // Each asked depth's breakpoint, the same on every column.
  std::vector<std::size_t> cut_of;
  for (const double depth : depths) {
    const double z = std::clamp(depth, -h, 0.0);
    cut_of.push_back(
        std::min_element(z_cut.begin(), z_cut.end(),
                         [z](double a, double b) { return std::abs(a - z) < std::abs(b - z); }) -
        z_cut.begin());
  }
  std::vector<std::vector<SymmetricTensor<2, dim>>> result(columns.size());
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const DerivativeWeights& w = weights[c];
    // Running integrals from the bottom face: txz, tyz, and G0 = int g, G1 = int s g.
    std::vector<std::array<double, 4>> at_cut(z_cut.size(), {{0, 0, 0, 0}});
    std::array<double, 4> run{{0, 0, 0, 0}};
    for (std::size_t k = 0; k + 1 < z_cut.size(); ++k) {
      for (unsigned int g = 0; g < gauss.size(); ++g) {
        const std::size_t q = k * gauss.size() + g;
        double f_xz = 0, f_yz = 0, f_zz = 0;
        for (std::size_t m = 0; m < w.samples.size(); ++m) {
          const auto& t = sample(w.samples[m], q);
          f_xz += w.dx[m] * t[0][0] + w.dy[m] * t[0][1];
          f_yz += w.dx[m] * t[0][1] + w.dy[m] * t[1][1];
          f_zz += w.dxx[m] * t[0][0] + 2 * w.dxy[m] * t[0][1] + w.dyy[m] * t[1][1];
        }
        run[0] -= wq[q] * f_xz;
        run[1] -= wq[q] * f_yz;
        run[2] += wq[q] * f_zz;
        run[3] += wq[q] * zq[q] * f_zz;
      }
      at_cut[k + 1] = run;
    }
    result[c].resize(depths.size());
    for (std::size_t d = 0; d < depths.size(); ++d) {
      const std::size_t k = cut_of[d];
      SymmetricTensor<2, dim> t = s[positions.size() * zq.size() + c * depths.size() + d];
      t[0][2] = at_cut[k][0];
      t[1][2] = at_cut[k][1];
      t[2][2] = z_cut[k] * at_cut[k][2] - at_cut[k][3];
      result[c][d] = t;
    }
  }
  return result;
}

std::vector<std::vector<PlyStress>>
PlateSolver::damage_stresses(const std::vector<std::array<double, 2>>& columns) const {
  std::vector<double> z;
  for (const DamageDepth& d : damage_depths(prm_))
    z.push_back(d.z);
  const auto t = recovered_stress_at(columns, z);
  std::vector<std::vector<PlyStress>> stress(columns.size());
  for (std::size_t c = 0; c < columns.size(); ++c)
    for (const auto& s : t[c])
      stress[c].push_back({{s[0][0], s[1][1], s[2][2], s[1][2], s[0][2], s[0][1]}});
  return stress;
}

} // namespace softimpact::fem
