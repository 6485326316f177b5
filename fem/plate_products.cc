// The explicit plate's cost is its K u product. This benchmark times PETSc's general sparse
// product, deal.II's MatrixFree operator (sum factorisation on Q2) and the upper triangle the
// stepping methods use (ours, in double and in float) on the plate's own mesh and dofs, beside
// the rate at which one core reads as many bytes as the upper triangle holds:
//   plate_products [FILE.prm] [REPEATS]   (built with -DSOFTIMPACT_MATRIX_FREE_BENCH=ON)
// Kept out of the library: the matrix-free headers cost a minute of compile on two cores.
#include <deal.II/base/vectorization.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/matrix_free.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>
#include <vector>

#include "fem/plate_model.h"
#include "fem/plate_solver.h"
#include "fem/symmetric_block_matrix.h"

namespace softimpact::fem {
using namespace dealii;

namespace {

using MfVector = LinearAlgebra::distributed::Vector<double>;
using VA = VectorizedArray<double>;

// Elasticity with the stiffness of each cell's centre, lane by lane.
class MatrixFreeStiffness {
public:
  MatrixFreeStiffness(const MatrixFree<dim, double>& mf,
                      const std::function<Stiffness(double)>& stiffness_at)
      : mf_(mf) {
    for (unsigned int b = 0; b < mf.n_cell_batches(); ++b) {
      SymmetricTensor<4, dim, VA> c;
      for (unsigned int lane = 0; lane < mf.n_active_entries_per_cell_batch(b); ++lane) {
        const Stiffness cl = stiffness_at(mf.get_cell_iterator(b, lane)->center()[2]);
        for (unsigned int i = 0; i < dim; ++i)
          for (unsigned int j = i; j < dim; ++j)
            for (unsigned int k = 0; k < dim; ++k)
              for (unsigned int l = k; l < dim; ++l)
                c[i][j][k][l][lane] = cl[i][j][k][l];
      }
      c_.push_back(c);
    }
  }
  void vmult(MfVector& dst, const MfVector& src) const {
    mf_.cell_loop(&MatrixFreeStiffness::local_apply, this, dst, src, true);
  }

private:
  void local_apply(const MatrixFree<dim, double>& mf, MfVector& dst, const MfVector& src,
                   const std::pair<unsigned int, unsigned int>& range) const {
    FEEvaluation<dim, 2, 3, dim, double> phi(mf);
    for (unsigned int b = range.first; b < range.second; ++b) {
      phi.reinit(b);
      phi.gather_evaluate(src, EvaluationFlags::gradients);
      for (const unsigned int q : phi.quadrature_point_indices())
        phi.submit_symmetric_gradient(c_[b] * phi.get_symmetric_gradient(q), q);
      phi.integrate_scatter(EvaluationFlags::gradients, dst);
    }
  }
  const MatrixFree<dim, double>& mf_;
  std::vector<SymmetricTensor<4, dim, VA>> c_;
};

double milliseconds_since(std::chrono::steady_clock::time_point t0, unsigned int repeats) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
         repeats;
}

} // namespace

// Times K u with the assembled PETSc matrix, with deal.II's MatrixFree (sum factorisation,
// QGauss(3), the cell's stiffness at its centre) and with the upper triangle in 3 x 3 blocks
// that the stepping methods use (symmetric_block_matrix.h, in double and in float), over
// `repeats` products of the same u; the largest difference of each to the first relative to its
// largest entry (the matrix-free operator is the same when each cell holds one material and
// QGauss(3) is its rule); the time to make the upper copy, and each copy's bytes.
struct StiffnessProducts {
  double sparse_ms, matrix_free_ms, difference;
  double symmetric_ms, symmetric_difference, copy_ms; // the upper triangle in 3 x 3 blocks
  double single_ms, single_difference;                // the same in float
  double bytes, single_bytes;                         // each one's values and indices
  static StiffnessProducts timed(PlateSolver& plate, unsigned int repeats);
};

// The rate [GB/s] at which one core reads `bytes` (two arrays of doubles, summed as a product's
// pairs are), the best of passes that take at least 0.2 s in all: the limit of a product that
// reads that many bytes, from the caches or from memory as its size decides.
double read_bandwidth(double bytes) {
  constexpr std::size_t lanes = 16; // sums apart: the adds' latency is not the limit
  const std::size_t n = std::max<std::size_t>(1024, static_cast<std::size_t>(bytes / 16)) /
                        lanes * lanes;
  std::vector<double> a(n, 1.0), b(n, 0.5);
  double best = INFINITY, sum = 0, spent = 0;
  int passes = 0;
  for (; passes < 5 || spent < 0.2; ++passes) {
    const auto t0 = std::chrono::steady_clock::now();
    double s[lanes] = {};
    for (std::size_t i = 0; i < n; i += lanes)
      for (std::size_t k = 0; k < lanes; ++k)
        s[k] += a[i + k] * b[i + k];
    for (const double x : s)
      sum += x;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, t);
    spent += t;
  }
  if (sum != passes * 0.5 * double(n))
    throw std::logic_error("read_bandwidth: the sums are wrong");
  return 2.0 * double(n) * sizeof(double) / best * 1e-9;
}

StiffnessProducts StiffnessProducts::timed(PlateSolver& plate, unsigned int repeats) {
  const auto& mapping_ = plate.mapping_;
  const auto& dof_handler_ = plate.dof_handler_;
  const auto& constraints_ = plate.constraints_;
  const auto& owned_ = plate.owned_;
  const auto& stiffness_ = plate.stiffness_;
  const MPI_Comm comm_ = plate.comm_;
  MatrixFree<dim, double> mf;
  typename MatrixFree<dim, double>::AdditionalData data;
  data.tasks_parallel_scheme = MatrixFree<dim, double>::AdditionalData::none;
  data.mapping_update_flags = update_gradients | update_JxW_values;
  mf.reinit(mapping_, dof_handler_, constraints_, QGauss<1>(3), data);
  const MatrixFreeStiffness op(mf, [&plate](double z) { return plate.stiffness_at(z); });

  // The same u on both sides, zero on the constrained dofs.
  Vector u(owned_, comm_), ku(owned_, comm_);
  MfVector mu, mku;
  mf.initialize_dof_vector(mu);
  mf.initialize_dof_vector(mku);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> draw(-1.0, 1.0);
  for (const auto i : owned_) {
    const double x = constraints_.is_constrained(i) ? 0.0 : draw(rng);
    u[i] = x;
    mu[i] = x;
  }
  u.compress(VectorOperation::insert);

  auto t0 = std::chrono::steady_clock::now();
  for (unsigned int r = 0; r < repeats; ++r)
    stiffness_.vmult(ku, u);
  const double sparse = milliseconds_since(t0, repeats);
  t0 = std::chrono::steady_clock::now();
  for (unsigned int r = 0; r < repeats; ++r)
    op.vmult(mku, mu);
  const double matrix_free = milliseconds_since(t0, repeats);

  double diff = 0, largest = 0;
  for (const auto i : owned_) {
    if (constraints_.is_constrained(i))
      continue;
    diff = std::max(diff, std::abs(ku[i] - mku[i]));
    largest = std::max(largest, std::abs(ku[i]));
  }
  diff = Utilities::MPI::max(diff, comm_);
  largest = Utilities::MPI::max(largest, comm_);

  t0 = std::chrono::steady_clock::now();
  const SymmetricBlockMatrix<double> upper(stiffness_);
  const double copy = milliseconds_since(t0, 1);
  const SymmetricBlockMatrix<float> single(stiffness_);
  Vector su(owned_, comm_), fu(owned_, comm_);
  t0 = std::chrono::steady_clock::now();
  for (unsigned int r = 0; r < repeats; ++r)
    upper.vmult(su, u);
  const double symmetric = milliseconds_since(t0, repeats);
  t0 = std::chrono::steady_clock::now();
  for (unsigned int r = 0; r < repeats; ++r)
    single.vmult(fu, u);
  const double single_ms = milliseconds_since(t0, repeats);
  su.add(-1.0, ku);
  fu.add(-1.0, ku);
  return {sparse,
          matrix_free,
          diff / largest,
          symmetric,
          su.linfty_norm() / ku.linfty_norm(),
          copy,
          single_ms,
          fu.linfty_norm() / ku.linfty_norm(),
          Utilities::MPI::sum(double(upper.bytes()), comm_),
          Utilities::MPI::sum(double(single.bytes()), comm_)};
}

} // namespace softimpact::fem

int main(int argc, char** argv) {
  using namespace softimpact::fem;
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  try {
    const PlateParameters p = argc > 1 ? read_plate_parameters(argv[1]) : PlateParameters{};
    const unsigned int repeats = argc > 2 ? static_cast<unsigned int>(std::atoi(argv[2])) : 200;
    if (repeats == 0)
      throw std::invalid_argument("REPEATS must be a whole number > 0");
    PlateSolver plate(p, MPI_COMM_WORLD);
    const auto t = StiffnessProducts::timed(plate, repeats);
    const double in_double = read_bandwidth(t.bytes), in_float = read_bandwidth(t.single_bytes),
                 from_memory = read_bandwidth(1e9);
    if (process_rank() == 0)
      std::cout << plate.n_dofs() << " dofs, " << plate.n_cells() << " cells, " << repeats
                << " products: sparse " << t.sparse_ms << " ms, matrix-free " << t.matrix_free_ms
                << " ms (" << t.sparse_ms / t.matrix_free_ms << " x); largest difference "
                << t.difference << " of the largest entry; upper triangle in 3 x 3 blocks "
                << t.symmetric_ms << " ms (" << t.sparse_ms / t.symmetric_ms << " x), differs by "
                << t.symmetric_difference << ", copied in " << t.copy_ms
                << " ms; the same in float " << t.single_ms << " ms (" << t.sparse_ms / t.single_ms
                << " x), differs by " << t.single_difference << "\nupper triangle " << t.bytes / 1e6
                << " MB, read at " << in_double << " GB/s by one core (" << from_memory
                << " GB/s from memory): at least " << t.bytes / in_double * 1e-6 << " ms, took "
                << t.symmetric_ms << " (" << t.symmetric_ms * 1e6 / double(plate.n_dofs())
                << " ns a dof); in float " << t.single_bytes / 1e6 << " MB at " << in_float
                << " GB/s: at least " << t.single_bytes / in_float * 1e-6 << " ms, took "
                << t.single_ms << " (" << t.single_ms * 1e6 / double(plate.n_dofs())
                << " ns a dof)\n";
  } catch (const std::exception& e) {
    std::cerr << "plate_products: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
