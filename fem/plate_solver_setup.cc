// Mesh, degrees of freedom, matrices, static solve, critical explicit step.
#include "fem/mesh_steps.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "fem/laminate.h"
#include "fem/plate_solver.h"
#include "fem/symmetric_block_matrix.h"

namespace softimpact::fem {
using namespace dealii;

namespace {

// Equal steps.
std::vector<double> uniform_steps(double length, unsigned int n) {
  return std::vector<double>(n, length / n);
}

} // namespace

unsigned long degrees_of_freedom(const PlateParameters& p) {
  const unsigned long layers = element_layer_count(p);
  const unsigned long nx = in_plane_steps(p, 0).size(), ny = in_plane_steps(p, 1).size();
  return 3ul * (2 * nx + 1) * (2 * ny + 1) * (2 * layers + 1); // Q2: three per node
}

PlateSolver::PlateSolver(const PlateParameters& parameters, MPI_Comm communicator)
    : prm_(parameters), comm_(communicator), triangulation_(communicator),
      // Q2 with full 3x3x3 Gauss does not lock on thin plates (docs/plate.md); its nodes are
      // the Gauss-Lobatto points, so the Lobatto quadrature gives the diagonal mass.
      fe_(FE_Q<dim>(2), dim), dof_handler_(triangulation_) {
  validate(prm_);
  make_mesh();
  setup_dofs();
  assemble_matrices();
  index_top_face();
}

PlateSolver::~PlateSolver() = default;

// Through-thickness rule of an element spanning [z_bottom, z_top]: 3 Gauss points in each
// piece between ply-group interfaces, so a piecewise-constant stiffness is integrated exactly.
static Quadrature<1> ply_by_ply_rule(double z_bottom, double z_top,
                                     const std::vector<double>& interfaces) {
  std::vector<double> cuts = {z_bottom};
  for (const double z : interfaces)
    if (z > z_bottom + 1e-12 * (z_top - z_bottom) && z < z_top - 1e-12 * (z_top - z_bottom))
      cuts.push_back(z);
  cuts.push_back(z_top);
  std::sort(cuts.begin(), cuts.end());
  const QGauss<1> gauss(3);
  std::vector<Point<1>> points;
  std::vector<double> weights;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = (cuts[k] - z_bottom) / (z_top - z_bottom),
                 b = (cuts[k + 1] - z_bottom) / (z_top - z_bottom);
    for (unsigned int q = 0; q < gauss.size(); ++q) {
      points.emplace_back(a + (b - a) * gauss.point(q)[0]);
      weights.push_back((b - a) * gauss.weight(q));
    }
  }
  return Quadrature<1>(points, weights);
}

unsigned int PlateSolver::group_at(double z) const {
  for (unsigned int g = 0; g < group_bottom_.size(); ++g)
    if (z >= group_bottom_[g])
      return g; // groups are ordered top to bottom
  return static_cast<unsigned int>(group_bottom_.size() - 1);
}

void PlateSolver::make_mesh() {
  // Element layers follow the ply groups so that each cell holds one material, unless
  // element_layers > 0: then equal layers, each integrated ply by ply.
  std::vector<double> z_steps;        // from bottom (z = -h) to top (z = 0)
  std::vector<double> cell_layer_top; // top z of the cells of each material id
  const bool ply_by_ply = prm_.material == MaterialType::orthotropic && prm_.element_layers > 0;
  if (prm_.material == MaterialType::isotropic) {
    z_steps = uniform_steps(prm_.thickness, prm_.layers_isotropic);
    group_c_ = {isotropic_stiffness(prm_.young, prm_.poisson)};
    group_rho_ = {prm_.density_isotropic};
    group_bottom_ = {-prm_.thickness};
    cell_layer_top = {0.0};
  } else {
    const auto groups = group_plies(parse_layup(prm_.layup), prm_.thickness);
    if (groups.size() > 250)
      throw std::runtime_error("Layup has more than 250 ply groups");
    const Stiffness ply = orthotropic_ply_stiffness(prm_);
    for (const auto& g : groups) {
      group_c_.push_back(rotate_about_z(ply, g.angle_deg));
      group_rho_.push_back(prm_.density_ply);
      group_bottom_.push_back(g.z_bottom);
    }
    group_bottom_.back() = -prm_.thickness;
    if (ply_by_ply) {
      z_steps = uniform_steps(prm_.thickness, prm_.element_layers);
      for (unsigned int l = 0; l < prm_.element_layers; ++l)
        cell_layer_top.push_back(-prm_.thickness * l / prm_.element_layers);
    } else {
      for (auto g = groups.rbegin(); g != groups.rend(); ++g) {
        const auto s = uniform_steps(g->z_top - g->z_bottom, prm_.layers_per_group);
        z_steps.insert(z_steps.end(), s.begin(), s.end());
      }
      for (const auto& g : groups)
        cell_layer_top.push_back(g.z_top);
    }
  }
  // One volume rule per material id.
  const QGauss<1> gauss(3);
  for (unsigned int id = 0; id < cell_layer_top.size(); ++id) {
    if (!ply_by_ply) {
      cell_quadrature_.push_back(QGauss<dim>(3));
      continue;
    }
    const double top_z = cell_layer_top[id],
                 bottom_z = top_z - prm_.thickness / prm_.element_layers;
    cell_quadrature_.push_back(
        QAnisotropic<dim>(gauss, gauss, ply_by_ply_rule(bottom_z, top_z, group_bottom_)));
  }
  std::vector<std::vector<double>> steps = {in_plane_steps(prm_, 0), in_plane_steps(prm_, 1),
                                            z_steps};
  layer_z_ = {-prm_.thickness};
  for (const double h : z_steps)
    layer_z_.push_back(layer_z_.back() + h);
  layer_z_.back() = 0.0;
  for (unsigned int axis = 0; axis < 2; ++axis) {
    std::vector<double>& v = axis == 0 ? top_xv_ : top_yv_;
    v = {0.0};
    for (const double h : steps[axis])
      v.push_back(v.back() + h);
  }

  // Built serially, labelled, then handed to p4est: every rank holds the same coarse mesh.
  Triangulation<dim> coarse;
  GridGenerator::subdivided_hyper_rectangle(coarse, steps, Point3(0, 0, -prm_.thickness),
                                            Point3(prm_.length_x, prm_.length_y, 0), true);
  const double x0 = 0.5 * (prm_.length_x - prm_.window_x),
               y0 = 0.5 * (prm_.length_y - prm_.window_y);
  const double tol = 1e-9 * std::min(prm_.length_x, prm_.length_y);
  for (const auto& cell : coarse.active_cell_iterators()) {
    const double zc = cell->center()[2];
    types::material_id id = 0;
    for (unsigned int g = 0; g < cell_layer_top.size(); ++g)
      if (zc < cell_layer_top[g])
        id = g; // ordered top to bottom
    cell->set_material_id(id);
    if (prm_.support != SupportType::clamped_window)
      continue;
    for (const auto f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != bottom)
        continue;
      const Point3 c = cell->face(f)->center();
      const bool inside = c[0] > x0 + tol && c[0] < x0 + prm_.window_x - tol && c[1] > y0 + tol &&
                          c[1] < y0 + prm_.window_y - tol;
      if (!inside)
        cell->face(f)->set_boundary_id(window_rim);
    }
  }
  triangulation_.copy_triangulation(coarse);
}

void PlateSolver::setup_dofs() {
  dof_handler_.distribute_dofs(fe_);
  owned_ = dof_handler_.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_handler_, relevant_);

  constraints_.clear();
  constraints_.reinit(relevant_);
  const Functions::ZeroFunction<dim> zero(dim);
  const FEValuesExtractors::Scalar ux(0), uy(1), uz(2);
  switch (prm_.support) {
  case SupportType::clamped:
    for (const types::boundary_id b : {x_min, x_max, y_min, y_max})
      VectorTools::interpolate_boundary_values(mapping_, dof_handler_, b, zero, constraints_);
    break;
  case SupportType::simply_supported:
    // w = 0 and the displacement along the edge = 0 on the whole side face; the rotation
    // about the edge stays free (the "hard" simple support of the 3D exact solutions).
    for (const types::boundary_id b : {x_min, x_max})
      VectorTools::interpolate_boundary_values(mapping_, dof_handler_, b, zero, constraints_,
                                               fe_.component_mask(uy) | fe_.component_mask(uz));
    for (const types::boundary_id b : {y_min, y_max})
      VectorTools::interpolate_boundary_values(mapping_, dof_handler_, b, zero, constraints_,
                                               fe_.component_mask(ux) | fe_.component_mask(uz));
    break;
  case SupportType::clamped_window:
    VectorTools::interpolate_boundary_values(mapping_, dof_handler_, window_rim, zero,
                                             constraints_);
    break;
  }
  constraints_.close();

  DynamicSparsityPattern dsp(relevant_);
  DoFTools::make_sparsity_pattern(dof_handler_, dsp, constraints_, false);
  SparsityTools::distribute_sparsity_pattern(dsp, owned_, comm_, relevant_);
  stiffness_.reinit(owned_, owned_, dsp, comm_);
  mass_.reinit(owned_, owned_, dsp, comm_);
  newmark_matrix_.reinit(owned_, owned_, dsp, comm_);

  for (Vector* v :
       {&lumped_mass_, &inverse_lumped_mass_, &u_, &v_, &internal_force_, &point_load_, &pattern_})
    v->reinit(owned_, comm_);
  u_ghost_.reinit(owned_, relevant_, comm_);
  v_ghost_.reinit(owned_, relevant_, comm_);
}

void PlateSolver::assemble_matrices() {
  const QGaussLobatto<dim> lobatto(3);
  std::vector<std::unique_ptr<FEValues<dim>>> fv_of_id;
  for (const auto& q : cell_quadrature_)
    fv_of_id.push_back(std::make_unique<FEValues<dim>>(
        mapping_, fe_, q,
        update_values | update_gradients | update_quadrature_points | update_JxW_values));
  FEValues<dim> fl(mapping_, fe_, lobatto,
                   update_values | update_quadrature_points | update_JxW_values);
  const FEValuesExtractors::Vector disp(0);
  const unsigned int n = fe_.n_dofs_per_cell();
  FullMatrix<double> ke(n, n), me(n, n);
  dealii::Vector<double> mle(n);
  std::vector<types::global_dof_index> dofs(n);
  std::vector<SymmetricTensor<2, dim>> eps(n), sig(n);
  std::vector<Tensor1> phi(n);

  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    FEValues<dim>& fv = *fv_of_id[cell->material_id()];
    fv.reinit(cell);
    fl.reinit(cell);
    ke = 0;
    me = 0;
    mle = 0;
    for (const unsigned int q : fv.quadrature_point_indices()) {
      const double z = fv.quadrature_point(q)[2];
      const Stiffness& c = stiffness_at(z);
      const double rho = group_rho_[group_at(z)];
      for (unsigned int i = 0; i < n; ++i) {
        eps[i] = fv[disp].symmetric_gradient(i, q);
        sig[i] = c * eps[i];
        phi[i] = fv[disp].value(i, q);
      }
      const double w = fv.JxW(q);
      for (unsigned int i = 0; i < n; ++i)
        for (unsigned int j = 0; j <= i; ++j) {
          ke(i, j) += (sig[i] * eps[j]) * w;
          me(i, j) += rho * (phi[i] * phi[j]) * w;
        }
    }
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < i; ++j) {
        ke(j, i) = ke(i, j);
        me(j, i) = me(i, j);
      }
    // Lobatto quadrature on the nodes: the mass is diagonal; row sums keep it exact anyway.
    for (const unsigned int q : fl.quadrature_point_indices())
      for (unsigned int i = 0; i < n; ++i) {
        const unsigned int ci = fe_.system_to_component_index(i).first;
        mle(i) += group_rho_[group_at(fl.quadrature_point(q)[2])] *
                  fl.shape_value_component(i, q, ci) * fl.shape_value_component(i, q, ci) *
                  fl.JxW(q);
      }
    cell->get_dof_indices(dofs);
    constraints_.distribute_local_to_global(ke, dofs, stiffness_);
    constraints_.distribute_local_to_global(me, dofs, mass_);
    lumped_mass_.add(dofs, mle); // raw, also on constrained dofs (total mass)
  }
  stiffness_.compress(VectorOperation::add);
  mass_.compress(VectorOperation::add);
  lumped_mass_.compress(VectorOperation::add);

  for (const auto i : owned_)
    inverse_lumped_mass_[i] = constraints_.is_constrained(i) ? 0.0 : 1.0 / lumped_mass_[i];
  inverse_lumped_mass_.compress(VectorOperation::insert);
}

double PlateSolver::mass() const {
  // Three components per node: the lumped mass vector sums to 3 x the mass.
  double s = 0;
  for (const auto i : owned_)
    s += lumped_mass_[i];
  return Utilities::MPI::sum(s, comm_) / 3.0;
}

Vector PlateSolver::assemble_static_load() const {
  if (prm_.static_load == StaticLoadType::point) {
    std::vector<Point3> pts;
    std::vector<Tensor1> f;
    if (Utilities::MPI::this_mpi_process(comm_) == 0) {
      pts.emplace_back(0.5 * prm_.length_x, 0.5 * prm_.length_y, 0.0);
      Tensor1 down;
      down[2] = -prm_.load_magnitude;
      f.push_back(down);
    }
    return assemble_point_forces(pts, f);
  }
  // Pressure on the top face, along -z.
  Vector load(owned_, comm_);
  const QGauss<dim - 1> q_face(4); // one order above Q2 for the sinusoid
  FEFaceValues<dim> fv(mapping_, fe_, q_face,
                       update_values | update_quadrature_points | update_JxW_values);
  const unsigned int n = fe_.n_dofs_per_cell();
  dealii::Vector<double> fe_load(n);
  std::vector<types::global_dof_index> dofs(n);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    for (const auto f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != top)
        continue;
      fv.reinit(cell, f);
      fe_load = 0;
      for (const unsigned int q : fv.quadrature_point_indices()) {
        const Point3& x = fv.quadrature_point(q);
        double q_z = -prm_.load_magnitude;
        if (prm_.static_load == StaticLoadType::sinusoidal)
          q_z *= std::sin(M_PI * x[0] / prm_.length_x) * std::sin(M_PI * x[1] / prm_.length_y);
        for (unsigned int i = 0; i < n; ++i)
          fe_load(i) += fv.shape_value_component(i, q, 2) * q_z * fv.JxW(q);
      }
      cell->get_dof_indices(dofs);
      load.add(dofs, fe_load);
    }
  }
  load.compress(VectorOperation::add);
  return load;
}

void PlateSolver::set_load_pattern(const Vector& pattern) {
  pattern_ = pattern;
}

Vector PlateSolver::effective_load() const {
  Vector f(point_load_);
  if (pattern_scale_ != 0.0)
    f.add(pattern_scale_, pattern_);
  // Homogeneous supports: a force on a fixed node goes into the support, not the plate.
  constraints_.set_zero(f);
  return f;
}

void PlateSolver::solve_static() {
  const Vector f = effective_load();
  SolverControl control(1, 0);
  PETScWrappers::SparseDirectMUMPS solver(control, comm_);
  solver.set_symmetric_mode(true);
  solver.solve(stiffness_, u_, f);
  constraints_.distribute(u_);
  v_ = 0;
}

double PlateSolver::strain_energy() const {
  Vector ku(owned_, comm_);
  multiply_stiffness(ku, u_);
  return 0.5 * (u_ * ku);
}

double PlateSolver::kinetic_energy() const {
  if (method_ == TimeMethod::explicit_central_difference) {
    Vector mv(v_);
    mv.scale(lumped_mass_);
    return 0.5 * (v_ * mv);
  }
  Vector mv(owned_, comm_);
  mass_.vmult(mv, v_);
  return 0.5 * (v_ * mv);
}

double PlateSolver::critical_time_step() {
  if (critical_dt_ > 0)
    return critical_dt_;
  constexpr unsigned int power_iterations = 300;
  // Power iteration for the largest eigenvalue of M_L^-1 K on the free dofs. The Rayleigh
  // quotient x.Kx / x.M_L x never exceeds lambda_max, so it is refined until it stalls.
  // The start vector depends on the node positions, not the dof numbering, and the number of
  // iterations is fixed: the estimate (and the default time step) is the same on any number
  // of ranks.
  Vector x(owned_, comm_), kx(owned_, comm_), mx(owned_, comm_);
  std::map<types::global_dof_index, Point3> support;
  DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support);
  for (unsigned int c = 0; c < dim; ++c)
    for (const auto i :
         DoFTools::extract_dofs(dof_handler_, fe_.component_mask(FEValuesExtractors::Scalar(c)))) {
      const Point3& s = support.at(i);
      x[i] = 1.0 + 0.5 * std::sin(1e3 * (12.9898 * s[0] + 78.233 * s[1] + 37.719 * s[2]) + c);
    }
  x.compress(VectorOperation::insert);
  x.scale(inverse_lumped_mass_); // zero on constrained dofs
  double lambda = 0;
  for (unsigned int it = 0; it < power_iterations; ++it) {
    stiffness_.vmult(kx, x);
    mx = x;
    mx.scale(lumped_mass_);
    lambda = (x * kx) / (x * mx);
    x = kx;
    x.scale(inverse_lumped_mass_);
    x /= x.l2_norm();
  }
  const double dt = 2.0 / std::sqrt(lambda);
  // A plate whose moduli, density or thickness leave its stiffness or mass out of the range of
  // doubles has no step to take: refused before it runs (a NaN step would pass every check).
  if (!std::isfinite(dt) || !(dt > 0)) {
    std::ostringstream o;
    o << "the plate's explicit critical step is " << dt
      << " s, not a finite positive time: its stiffness or mass is out of range (Geometry/"
         "Thickness = "
      << prm_.thickness << " m, ";
    if (prm_.material == MaterialType::isotropic)
      o << "Material/Young modulus = " << prm_.young << " Pa, Density = " << prm_.density_isotropic
        << " kg/m^3";
    else
      o << "Material/E11 = " << prm_.E11 << " Pa, E22 = " << prm_.E22 << " Pa, E33 = " << prm_.E33
        << " Pa, Ply density = " << prm_.density_ply << " kg/m^3";
    o << "; allowed: moduli, densities and sizes whose wave speed and mass are finite and > 0)";
    throw std::invalid_argument(o.str());
  }
  critical_dt_ = dt;
  return critical_dt_;
}

} // namespace softimpact::fem
