// Time integration (explicit central difference, Newmark average acceleration, modal
// superposition) and the natural modes.
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/slepc_solver.h>
#include <deal.II/lac/slepc_spectral_transformation.h>

#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "fem/library_messages.h"
#include "fem/local_values.h"
#include "fem/plate_solver.h"
#include "fem/symmetric_block_matrix.h"

namespace softimpact::fem {
using namespace dealii;

void PlateSolver::start_dynamics(TimeMethod method, double dt) {
  if (method == TimeMethod::automatic)
    throw std::invalid_argument("start_dynamics: choose a method (see plate_command for 'auto')");
  if (!(dt > 0))
    throw std::invalid_argument("start_dynamics: time step must be > 0");
  method_ = method;
  dt_ = dt;
  upper_stiffness_.reset();
  upper_stiffness_single_.reset();
  switch (method) {
  case TimeMethod::explicit_central_difference: {
    const double dt_crit = critical_time_step();
    if (prm_.enforce_critical_step && dt > dt_crit) {
      std::ostringstream s;
      s << "Explicit time step " << dt << " s exceeds the estimated critical step " << dt_crit
        << " s (2/omega_max of the lumped-mass mesh): the central-difference scheme would "
           "diverge. Use Transient/Time step <= "
        << dt_crit << " or the newmark method.";
      throw UnstableStep(s.str(), dt_crit);
    }
    if (prm_.explicit_values == StiffnessValues::single)
      upper_stiffness_single_ = std::make_unique<SymmetricBlockMatrix<float>>(stiffness_);
    else
      upper_stiffness_ = std::make_unique<SymmetricBlockMatrix<double>>(stiffness_);
    multiply_stiffness(internal_force_, u_);
    break;
  }
  case TimeMethod::newmark: {
    // Double: the right-hand side's K u must be the factorised K's for the energy to be kept.
    upper_stiffness_ = std::make_unique<SymmetricBlockMatrix<double>>(stiffness_);
    // Effective matrix K + 4/dt^2 M, factorised by MUMPS on the first solve and reused.
    newmark_matrix_ = 0;
    newmark_matrix_.add(1.0, stiffness_);
    newmark_matrix_.add(4.0 / (dt * dt), mass_);
    newmark_control_ = std::make_unique<SolverControl>(1, 0);
    newmark_solver_ = std::make_unique<PETScWrappers::SparseDirectMUMPS>(*newmark_control_, comm_);
    newmark_solver_->set_symmetric_mode(true);
    break;
  }
  case TimeMethod::modal: {
    if (modes_.empty())
      compute_modes_below(prm_.frequency_cutoff);
    static_control_ = std::make_unique<SolverControl>(1, 0);
    static_solver_ = std::make_unique<PETScWrappers::SparseDirectMUMPS>(*static_control_, comm_);
    static_solver_->set_symmetric_mode(true);
    // Modal coordinates of the current state: q = Phi^T M u (modes M-orthonormal).
    Vector mu(owned_, comm_), mv(owned_, comm_);
    mass_.vmult(mu, u_);
    mass_.vmult(mv, v_);
    q_.assign(modes_.size(), 0.0);
    qdot_.assign(modes_.size(), 0.0);
    for (unsigned int i = 0; i < modes_.size(); ++i) {
      q_[i] = modes_[i] * mu;
      qdot_[i] = modes_[i] * mv;
    }
    // The state is now the projection on the kept modes.
    u_ = 0;
    v_ = 0;
    for (unsigned int i = 0; i < modes_.size(); ++i) {
      u_.add(q_[i], modes_[i]);
      v_.add(qdot_[i], modes_[i]);
    }
    break;
  }
  default:
    break;
  }
}

void PlateSolver::advance() {
  if (dt_ <= 0)
    throw std::logic_error("advance: call start_dynamics first");
  if (method_ == TimeMethod::explicit_central_difference)
    work_ += step_explicit();
  else
    work_ += step_implicit();
  time_ += dt_;
  ++step_;
}

double PlateSolver::step_implicit() {
  const Vector f = effective_load();
  Vector u_old(u_);
  if (method_ == TimeMethod::newmark)
    step_newmark(f);
  else if (method_ == TimeMethod::modal)
    step_modal(f);
  else
    throw std::logic_error("advance: no method");
  // Work of the load held over the step: f . (u_{n+1} - u_n).
  u_old.sadd(-1.0, 1.0, u_);
  return f * u_old;
}

namespace {

void one_rank_only(const MPI_Comm& comm) {
  if (Utilities::MPI::n_mpi_processes(comm) != 1)
    throw std::logic_error("the plate's state can be saved on one rank only");
}

std::vector<double> values_of(const Vector& x, const IndexSet& owned) {
  std::vector<double> out;
  out.reserve(owned.n_elements());
  for (const types::global_dof_index i : owned)
    out.push_back(x(i));
  return out;
}

void set_values(Vector& x, const IndexSet& owned, const std::vector<double>& values) {
  if (values.size() != owned.n_elements())
    throw std::invalid_argument("the plate's saved state has " + std::to_string(values.size()) +
                                " degrees of freedom, this plate " +
                                std::to_string(owned.n_elements()));
  std::size_t k = 0;
  for (const types::global_dof_index i : owned)
    x(i) = values[k++];
  x.compress(VectorOperation::insert);
}

} // namespace

PlateState PlateSolver::dynamic_state() const {
  one_rank_only(comm_);
  PlateState s;
  s.u = values_of(u_, owned_);
  s.v = values_of(v_, owned_);
  s.q = q_;
  s.q_dot = qdot_;
  s.time = time_;
  s.work = work_;
  s.dt = dt_;
  s.step = step_;
  return s;
}

void PlateSolver::restore_dynamic_state(const PlateState& s) {
  one_rank_only(comm_);
  if (s.dt != dt_ || s.q.size() != q_.size() || s.q_dot.size() != qdot_.size())
    throw std::invalid_argument("the plate's saved state is of another step or method");
  set_values(u_, owned_, s.u);
  set_values(v_, owned_, s.v);
  q_ = s.q;
  qdot_ = s.q_dot;
  time_ = s.time;
  work_ = s.work;
  step_ = static_cast<unsigned int>(s.step);
  // What the explicit step carries from the last one: K u, the same product it made there.
  if (method_ == TimeMethod::explicit_central_difference)
    multiply_stiffness(internal_force_, u_);
}

void PlateSolver::multiply_stiffness(Vector& dst, const Vector& src) const {
  if (upper_stiffness_single_)
    upper_stiffness_single_->vmult(dst, src);
  else if (upper_stiffness_)
    upper_stiffness_->vmult(dst, src);
  else
    stiffness_.vmult(dst, src);
}

double PlateSolver::step_explicit() {
  // Velocity Verlet (= central difference) with the diagonal Lobatto mass:
  // v+ = v + dt/2 M^-1 (f - K u); u += dt v+; v = v+ + dt/2 M^-1 (f - K u_new), in one pass
  // over the entries each (no vector made per step). M^-1 is 0 on a supported dof: its load
  // moves nothing and does no work, so f is not cleared there.
  const std::size_t n = owned_.n_elements();
  const double h = 0.5 * dt_, scale = pattern_scale_;
  const bool patterned = scale != 0.0;
  double work = 0;
  {
    const ConstLocalValues point(point_load_), pattern(pattern_), m_inv(inverse_lumped_mass_),
        ku(internal_force_);
    LocalValues u(u_), v(v_);
    for (std::size_t i = 0; i < n; ++i) {
      const double f = patterned ? point[i] + scale * pattern[i] : point[i];
      v[i] += h * (f - ku[i]) * m_inv[i];
      const double du = dt_ * v[i];
      u[i] += du;
      work += f * du;
    }
  }
  multiply_stiffness(internal_force_, u_);
  const ConstLocalValues point(point_load_), pattern(pattern_), m_inv(inverse_lumped_mass_),
      ku(internal_force_);
  LocalValues v(v_);
  for (std::size_t i = 0; i < n; ++i) {
    const double f = patterned ? point[i] + scale * pattern[i] : point[i];
    v[i] += h * (f - ku[i]) * m_inv[i];
  }
  return Utilities::MPI::sum(work, comm_);
}

void PlateSolver::step_newmark(const Vector& f) {
  // Average acceleration = implicit midpoint for a linear system: energy is kept exactly and
  // the work f . du equals the energy change. With du = u_{n+1} - u_n:
  // (K + 4/dt^2 M) du = 4/dt M v_n + 2 f - 2 K u_n,  v_{n+1} = 2 du/dt - v_n.
  Vector rhs(owned_, comm_), tmp(owned_, comm_), du(owned_, comm_);
  mass_.vmult(rhs, v_);
  rhs *= 4.0 / dt_;
  rhs.add(2.0, f);
  multiply_stiffness(tmp, u_);
  rhs.add(-2.0, tmp);
  constraints_.set_zero(rhs);
  newmark_solver_->solve(newmark_matrix_, du, rhs);
  constraints_.set_zero(du);
  u_ += du;
  v_.sadd(-1.0, 2.0 / dt_, du);
}

void PlateSolver::step_modal(const Vector& f) {
  // Each mode is an oscillator under a load constant over the step: integrated exactly.
  for (unsigned int i = 0; i < modes_.size(); ++i) {
    const double w = omega_[i], p = modes_[i] * f;
    const double c = std::cos(w * dt_), s = std::sin(w * dt_);
    const double q_static = p / (w * w);
    const double q0 = q_[i] - q_static, qd0 = qdot_[i];
    q_[i] = q_static + q0 * c + qd0 / w * s;
    qdot_[i] = -q0 * w * s + qd0 * c;
  }
  u_ = 0;
  v_ = 0;
  for (unsigned int i = 0; i < modes_.size(); ++i) {
    u_.add(q_[i], modes_[i]);
    v_.add(qdot_[i], modes_[i]);
  }
  // Static correction (mode-acceleration method): the modes above the cut-off respond
  // quasi-statically, r = K^-1 f - sum_i phi_i (phi_i . f) / omega_i^2. Without it a point
  // load converges slowly with the number of modes (12 % error at 37 modes on the coupon).
  if (f.linfty_norm() == 0.0)
    return;
  Vector r(owned_, comm_);
  static_solver_->solve(stiffness_, r, f);
  constraints_.set_zero(r);
  for (unsigned int i = 0; i < modes_.size(); ++i)
    r.add(-(modes_[i] * f) / (omega_[i] * omega_[i]), modes_[i]);
  u_ += r;
}

std::vector<double> PlateSolver::compute_modes(unsigned int n) {
  // A mesh has as many modes as free unknowns: asked for more, SLEPc says only "(none)".
  unsigned long free = 0;
  for (const auto i : owned_)
    free += constraints_.is_constrained(i) ? 0 : 1;
  free = Utilities::MPI::sum(free, comm_);
  if (n > free)
    throw std::invalid_argument("Modal/Number of modes = " + std::to_string(n) +
                                " is more than this mesh has: " + std::to_string(free) +
                                " free unknowns (allowed: at most that, or a finer Mesh)");
  // Shift-invert about 0 on K x = lambda M x: the lowest modes converge first. The inner
  // solves are MUMPS LU (PETSc options: the SLEPc wrapper reads them in EPSSetFromOptions).
  PetscOptionsSetValue(nullptr, "-st_ksp_type", "preonly");
  PetscOptionsSetValue(nullptr, "-st_pc_type", "lu");
  PetscOptionsSetValue(nullptr, "-st_pc_factor_mat_solver_type", "mumps");
  SolverControl control(1000, 1e-10);
  SLEPcWrappers::SolverKrylovSchur eigensolver(control, comm_);
  SLEPcWrappers::TransformationShiftInvert shift_invert(
      comm_, SLEPcWrappers::TransformationShiftInvert::AdditionalData(0.0));
  eigensolver.set_transformation(shift_invert);
  eigensolver.set_which_eigenpairs(EPS_TARGET_MAGNITUDE);
  eigensolver.set_target_eigenvalue(0.0);
  eigensolver.set_problem_type(EPS_GHEP);

  std::vector<PetscScalar> lambda;
  std::vector<Vector> x(n, Vector(owned_, comm_));
  try {
    eigensolver.solve(stiffness_, mass_, lambda, x, n);
  } catch (const std::exception& e) {
    // SLEPc says only its error number: say which solve failed and on what.
    throw std::invalid_argument(
        "the modal solver (SLEPc's Krylov-Schur, shift-invert about 0) could not find the "
        "plate's " +
        std::to_string(n) + " lowest modes (" + one_line(e.what()) +
        "): its stiffness and mass are out of the range it solves; check the Material and "
        "Geometry entries");
  }

  std::vector<unsigned int> order(lambda.size());
  for (unsigned int i = 0; i < order.size(); ++i)
    order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](unsigned a, unsigned b) { return lambda[a] < lambda[b]; });
  modes_.clear();
  omega_.clear();
  std::vector<double> hz;
  Vector mx(owned_, comm_);
  for (unsigned int k = 0; k < std::min<std::size_t>(n, order.size()); ++k) {
    Vector phi = x[order[k]];
    constraints_.set_zero(phi);
    mass_.vmult(mx, phi);
    phi /= std::sqrt(phi * mx); // M-orthonormal
    modes_.push_back(phi);
    omega_.push_back(std::sqrt(std::max(lambda[order[k]], 0.0)));
    hz.push_back(omega_.back() / (2 * M_PI));
  }
  return hz;
}

std::vector<double> PlateSolver::compute_modes_below(double f_cut) {
  constexpr unsigned int most = 256;
  for (unsigned int n = 8;;) {
    const auto hz = compute_modes(n);
    if (hz.back() > f_cut || n >= most) {
      unsigned int keep = 0;
      while (keep < hz.size() && hz[keep] <= f_cut)
        ++keep;
      keep = std::max(keep, 1u);
      modes_.resize(keep);
      omega_.resize(keep);
      return std::vector<double>(hz.begin(), hz.begin() + keep);
    }
    // Each batch starts afresh: guess the count below f_cut from this one (a plate's flexural
    // modes grow about linearly with the frequency), with a margin, rather than doubling.
    const double guess = 1.5 * n * f_cut / std::max(hz.back(), 1.0);
    n = std::min(most, std::max(2 * n, static_cast<unsigned int>(std::ceil(guess))));
  }
}

} // namespace softimpact::fem
