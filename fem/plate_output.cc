// VTU/PVTU output: displacement, velocity, applied nodal load and the stress tensor.
#include <filesystem>
#include <fstream>
#include <string>

#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include "fem/plate_solver.h"

namespace softimpact::fem {
using namespace dealii;

namespace {

void drop_date_line(const std::string& path) {
  std::ifstream in(path);
  std::string text, line;
  while (std::getline(in, line))
    if (line.rfind("#This file was generated", 0) != 0)
      text += line + "\n";
  in.close();
  const std::string tmp = path + ".tmp";
  std::ofstream(tmp) << text;
  std::filesystem::rename(tmp, path);
}

// sigma = C : eps(u) with the ply stiffness of the cell.
class StressPostprocessor : public DataPostprocessorTensor<dim> {
public:
  explicit StressPostprocessor(const PlateSolver& plate)
      : DataPostprocessorTensor<dim>("stress", update_gradients | update_quadrature_points),
        plate_(plate) {}
  void evaluate_vector_field(const DataPostprocessorInputs::Vector<dim>& in,
                             std::vector<dealii::Vector<double>>& out) const override {
    const auto cell = in.template get_cell<dim>();
    const double z_mid = cell->center()[2];
    for (unsigned int q = 0; q < in.solution_gradients.size(); ++q) {
      // Patch points on a ply interface are nudged into the cell's side of it.
      const double z = in.evaluation_points[q][2];
      const Stiffness& c = plate_.stiffness_at(z + 1e-9 * (z_mid - z));
      SymmetricTensor<2, dim> eps;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int j = i; j < dim; ++j)
          eps[i][j] = 0.5 * (in.solution_gradients[q][i][j] + in.solution_gradients[q][j][i]);
      const SymmetricTensor<2, dim> s = c * eps;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int j = 0; j < dim; ++j)
          out[q](Tensor<2, dim>::component_to_unrolled_index(TableIndices<2>(i, j))) = s[i][j];
    }
  }

private:
  const PlateSolver& plate_;
};
} // namespace

std::string PlateSolver::write_vtu(const std::string& dir, unsigned int counter,
                                   const std::vector<double>* top_pressure) const {
  sync_ghosts();
  Vector load_ghost(owned_, relevant_, comm_);
  load_ghost = effective_load();
  Vector pressure(owned_, comm_), pressure_ghost(owned_, relevant_, comm_);
  if (top_pressure) {
    for (std::size_t k = 0; k < top_dofs_.size(); ++k)
      pressure[top_dofs_[k]] = (*top_pressure)[top_nodes_[k]];
    pressure.compress(VectorOperation::insert);
    pressure_ghost = pressure;
  }
  const std::vector<DataComponentInterpretation::DataComponentInterpretation> vec(
      dim, DataComponentInterpretation::component_is_part_of_vector);
  const StressPostprocessor stress(*this);
  DataOut<dim> out;
  out.attach_dof_handler(dof_handler_);
  out.add_data_vector(u_ghost_, std::vector<std::string>(dim, "displacement"),
                      DataOut<dim>::type_dof_data, vec);
  out.add_data_vector(v_ghost_, std::vector<std::string>(dim, "velocity"),
                      DataOut<dim>::type_dof_data, vec);
  out.add_data_vector(load_ghost, std::vector<std::string>(dim, "applied_load"),
                      DataOut<dim>::type_dof_data, vec);
  if (top_pressure)
    out.add_data_vector(pressure_ghost, std::vector<std::string>(dim, "top_pressure"),
                        DataOut<dim>::type_dof_data, vec);
  out.add_data_vector(u_ghost_, stress);
  dealii::Vector<float> ply(triangulation_.n_active_cells());
  for (const auto& cell : triangulation_.active_cell_iterators())
    if (cell->is_locally_owned())
      ply(cell->active_cell_index()) = cell->material_id();
  out.add_data_vector(ply, "material_id"); // ply group, or element layer (Element layers > 0)
  out.build_patches(mapping_, 2);
  // No date in the files: a run's frames are then the same bytes each time (a resumed run's
  // among them). The pieces take the flag; the record (deal.II 9.4) does not, so its date
  // line goes afterwards.
  DataOutBase::VtkFlags flags;
  flags.print_date_and_time = false;
  out.set_flags(flags);
  const std::string record = out.write_vtu_with_pvtu_record(dir + "/", "plate", counter, comm_, 4);
  if (Utilities::MPI::this_mpi_process(comm_) == 0)
    drop_date_line(dir + "/" + record);
  return record;
}

} // namespace softimpact::fem
