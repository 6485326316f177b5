#include "fem/plate_command.h"
#include "fem/ranks.h"

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "fem/library_messages.h"
#include "fem/plate_solver.h"

namespace softimpact::fem {
namespace {
namespace fs = std::filesystem;
using dealii::Utilities::MPI::this_mpi_process;

const char* usage = "usage: softimpact plate FILE.prm [--no-limits]\n"
                    "                                     run the analysis the file describes\n"
                    "                                     (refused first if it surely does not\n"
                    "                                     fit the memory; --no-limits: run it)\n"
                    "       softimpact plate --print-parameters   print the documented defaults\n";

Point3 top_centre(const PlateParameters& p) {
  return Point3(0.5 * p.length_x, 0.5 * p.length_y, 0.0);
}

// A result that is not a finite number is an error, never a file (exit 3).
struct NotFinite : std::runtime_error {
  using std::runtime_error::runtime_error;
};
void finite_or_throw(double value, const std::string& what) {
  if (!std::isfinite(value))
    throw NotFinite("the " + what + " came out as " + std::to_string(value) +
                    ", not a finite number: the plate's parameters are out of the range its "
                    "solver can take (nothing was written)");
}

double gaussian_pulse(const PlateParameters& p, double t) {
  const double s = (t - p.pulse_centre) / p.pulse_width;
  return p.pulse_force * std::exp(-0.5 * s * s);
}

void run_static(PlateSolver& plate, bool root, const FileWriter& write_atomically) {
  const auto& p = plate.parameters();
  plate.set_load_pattern(plate.assemble_static_load());
  plate.set_pattern_scale(1.0);
  plate.solve_static();
  std::vector<Point3> pts;
  if (root)
    pts = {top_centre(p), Point3(0.5 * p.length_x, 0.5 * p.length_y, -0.5 * p.thickness)};
  const auto w = plate.displacement_at(pts);
  const double energy = plate.strain_energy(); // collective: every rank has it
  finite_or_throw(energy, "strain energy");    // on every rank: before the collective write
  const std::string vtu = plate.write_vtu(p.output_directory, 0);
  if (!root)
    return;
  for (const auto& x : w)
    finite_or_throw(x[2], "centre deflection");
  std::ostringstream csv;
  csv << std::setprecision(10) << "quantity,value\n"
      << "centre_deflection_top," << w[0][2] << "\ncentre_deflection_mid," << w[1][2]
      << "\nstrain_energy," << energy << "\n";
  write_atomically(p.output_directory + "/static.csv", csv.str());
  std::cout << std::setprecision(8) << "static: centre deflection (mid-plane) " << w[1][2]
            << " m, top " << w[0][2] << " m; strain energy " << energy << " J\n  wrote "
            << p.output_directory << "/static.csv and " << vtu << "\n";
}

void run_modal(PlateSolver& plate, bool root, const FileWriter& write_atomically) {
  const auto& p = plate.parameters();
  const auto hz = plate.compute_modes(p.n_modes);
  if (!root)
    return;
  for (const double f : hz)
    finite_or_throw(f, "natural frequency");
  std::ostringstream csv;
  csv << std::setprecision(10) << "mode,frequency_hz\n";
  for (unsigned int i = 0; i < hz.size(); ++i) {
    csv << i + 1 << "," << hz[i] << "\n";
    std::cout << "mode " << i + 1 << ": " << hz[i] << " Hz\n";
  }
  write_atomically(p.output_directory + "/modes.csv", csv.str());
}

void run_transient(PlateSolver& plate, bool root, const FileWriter& write_atomically) {
  const auto& p = plate.parameters();
  const double dt_crit = plate.critical_time_step();
  const double dt = p.time_step > 0 ? p.time_step : 0.9 * dt_crit;
  std::string why;
  const TimeMethod method = choose_time_method(p, dt, dt_crit, &why);
  if (root)
    std::cout << "transient: " << plate.n_dofs() << " dofs, explicit critical step " << dt_crit
              << " s, dt " << dt << " s\n  method: " << to_string(method) << " -- " << why << "\n";
  // Observed at the mid-plane centre: the top-face point under a point force sits on the
  // 3D point-load singularity (Boussinesq), which no mesh converges.
  std::vector<Point3> centre, load_point;
  std::vector<Tensor1> down;
  if (root) {
    load_point = {top_centre(p)};
    centre = {top_centre(p) + Point3(0, 0, -0.5 * p.thickness)};
    Tensor1 unit_down;
    unit_down[2] = -1.0;
    down = {unit_down};
  }
  plate.set_load_pattern(plate.assemble_point_forces(load_point, down));
  const auto t_prepare = std::chrono::steady_clock::now();
  plate.start_dynamics(method, dt);
  const auto t_start = std::chrono::steady_clock::now();
  if (root && method == TimeMethod::modal)
    std::cout << "  modal: " << plate.n_modes() << " modes below " << p.frequency_cutoff << " Hz\n";

  const unsigned int n_steps = static_cast<unsigned int>(std::ceil(p.end_time / dt - 1e-9));
  std::ostringstream csv;
  csv << std::setprecision(12)
      << "time,force,centre_deflection_mid,kinetic_energy,strain_energy,work\n";
  std::vector<std::pair<double, std::string>> pvd;
  auto record = [&](double force) {
    const auto w = plate.displacement_at(centre);
    const double ke = plate.kinetic_energy(), se = plate.strain_energy();
    if (root)
      csv << plate.time() << "," << force << "," << w[0][2] << "," << ke << "," << se << ","
          << plate.work_received() << "\n";
  };
  auto output = [&]() {
    pvd.emplace_back(plate.time(), plate.write_vtu(p.output_directory, plate.step_number()));
    if (root) {
      std::ostringstream s;
      dealii::DataOutBase::write_pvd_record(s, pvd);
      write_atomically(p.output_directory + "/plate.pvd", s.str());
    }
  };
  record(0.0);
  if (p.output_every > 0)
    output();
  for (unsigned int n = 0; n < n_steps; ++n) {
    const double force = gaussian_pulse(p, plate.time() + 0.5 * dt); // mid-step load
    plate.set_pattern_scale(force);
    plate.advance();
    record(force);
    if (!std::isfinite(plate.strain_energy()))
      throw NotFinite("transient diverged at step " + std::to_string(n + 1) +
                      " (its strain energy is not finite); transient.csv was not written");
    if (p.output_every > 0 && (n + 1) % p.output_every == 0)
      output();
  }
  const auto t_end = std::chrono::steady_clock::now();
  if (p.output_every == 0)
    output();
  if (root) {
    const auto seconds = [](auto a, auto b) {
      return std::chrono::duration<double>(b - a).count();
    };
    std::cout << "  wall time: prepare " << seconds(t_prepare, t_start) << " s, stepping "
              << seconds(t_start, t_end) << " s\n";
    write_atomically(p.output_directory + "/transient.csv", csv.str());
    std::cout << "  " << n_steps << " steps to t = " << plate.time() << " s; wrote "
              << p.output_directory << "/transient.csv and plate.pvd\n";
  }
}

// The fit check's verdict on rank 0, for every rank: empty, or why the plate does not fit.
std::string refusal_on_every_rank(const FitCheck& fits, const PlateParameters& p, bool root) {
  std::string why;
  if (root && fits)
    try {
      fits(p);
    } catch (const std::exception& e) {
      why = e.what();
      if (why.empty())
        why = "the plate does not fit this machine";
    }
  return dealii::Utilities::MPI::broadcast(MPI_COMM_WORLD, why, 0);
}

} // namespace

int plate_command(int argc, char** argv, const FileWriter& write_file, const FitCheck& fits) {
  // Initialise MPI (and PETSc/SLEPc) unless a caller, e.g. a test main, already did.
  int mpi_ready = 0;
  MPI_Initialized(&mpi_ready);
  std::unique_ptr<dealii::Utilities::MPI::MPI_InitFinalize> mpi;
  if (!mpi_ready)
    mpi = std::make_unique<dealii::Utilities::MPI::MPI_InitFinalize>(argc, argv, 1);
  quiet_petsc_errors();
  const bool root = this_mpi_process(MPI_COMM_WORLD) == 0;
  try {
    if (argc < 3) {
      if (root)
        std::cerr << usage;
      return 2;
    }
    const std::string arg = argv[2];
    if (arg == "--print-parameters") {
      if (root)
        std::cout << default_plate_parameters_text();
      return 0;
    }
    if (arg == "--help" || arg == "-h") {
      if (root)
        std::cout << usage;
      return 0;
    }
    // Everything is checked before anything is written.
    PlateParameters p;
    try {
      p = read_plate_parameters(arg);
    } catch (const std::exception& e) { // bad input: exit 2, as the other commands
      if (root)
        std::cerr << "softimpact plate: " << one_line(e.what()) << "\n";
      return 2;
    }
    const bool limits = !(argc > 3 && std::string(argv[3]) == "--no-limits");
    if (argc > 3 + !limits) {
      if (root)
        std::cerr << "softimpact plate: unknown argument '" << argv[3 + !limits]
                  << "' (allowed: FILE.prm [--no-limits])\n";
      return 2;
    }
    if (const std::string why = refusal_on_every_rank(limits ? fits : FitCheck{}, p, root);
        !why.empty()) {
      if (root)
        std::cerr << "softimpact plate: " << one_line(why) << "\n";
      return 2;
    }
    PlateSolver plate(p, MPI_COMM_WORLD);
    if (root) {
      fs::create_directories(p.output_directory);
      std::cout << "plate: " << p.length_x << " x " << p.length_y << " x " << p.thickness << " m, "
                << plate.n_cells() << " Q2 cells, " << plate.n_dofs() << " dofs, mass "
                << plate.mass() << " kg, "
                << dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) << " rank(s)\n";
    } else {
      plate.mass(); // collective
    }
    MPI_Barrier(MPI_COMM_WORLD);
    switch (p.analysis) {
    case AnalysisType::static_load:
      run_static(plate, root, write_file);
      break;
    case AnalysisType::modal:
      run_modal(plate, root, write_file);
      break;
    case AnalysisType::transient:
      run_transient(plate, root, write_file);
      break;
    }
    // Rank 0 writes the files after the collective work: every rank returns once they are
    // whole, so that a caller on any rank may read them.
    MPI_Barrier(MPI_COMM_WORLD);
    return 0;
  } catch (const NotFinite& e) {
    if (root)
      std::cerr << "softimpact plate: " << e.what() << "\n";
    return 3;
  } catch (const UnstableStep& e) { // a step the file asks for that its method cannot take
    if (root)
      std::cerr << "softimpact plate: " << one_line(e.what()) << "\n";
    return 2;
  } catch (const std::invalid_argument& e) { // a plate that cannot be run: bad input
    if (root)
      std::cerr << "softimpact plate: " << one_line(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    if (root)
      std::cerr << "softimpact plate: error: " << one_line(e.what()) << "\n";
    return 1;
  }
}

} // namespace softimpact::fem
