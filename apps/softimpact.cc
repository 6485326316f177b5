// softimpact: the command-line front end. Thin: it parses, dispatches and reports; the
// physics lives in dem/ and coupling/, the plate in fem/.
#include "apps/commands.h"
#include "coupling/bags.h"
#include "coupling/impact_run.h"
#include "coupling/progress_line.h"
#include "coupling/resources.h"
#include "coupling/run_files.h"
#include "coupling/scene.h"
#include "coupling/scene_run.h"
#include "coupling/stop_request.h"
#include "dem/io.h"
#include "studies/child_process.h"
#include "studies/paper_tests.h"
#include "studies/plots.h"
#include "studies/side_by_side.h"

#ifdef SOFTIMPACT_HAVE_FEM
#include "fem/library_messages.h"
#include "fem/plate_command.h"
#endif

#include <cstring>
#include <iostream>
#include <string>

namespace {

#ifdef SOFTIMPACT_HAVE_FEM
// `softimpact plate`'s resource check: the plate's memory, as `run` counts it for a plate rung.
void plate_fits_here(const softimpact::fem::PlateParameters& p) {
  softimpact::coupling::RunDemand d;
  d.memory.push_back(softimpact::coupling::plate_memory(
      static_cast<double>(softimpact::fem::degrees_of_freedom(p)),
      "Mesh/Cells x = " + std::to_string(p.cells_x) + ", Cells y = " + std::to_string(p.cells_y) +
          " with its element layers"));
  softimpact::coupling::check_fits({d}, 1,
                                   softimpact::coupling::machine_limits(p.output_directory, 1e6));
}
#endif

std::string plain(const char* what) {
#ifdef SOFTIMPACT_HAVE_FEM
  return softimpact::fem::one_line(what);
#else
  return what;
#endif
}

const char* usage =
    "usage: softimpact COMMAND [options]\n"
    "  paper --out DIR [--tests 1,..,7] [--jobs N] [--cache-dir D] [--dt DT]\n"
    "        [--max-steps N] [--stop-fraction F] [--repulsive-only] [--target-overlap D]\n"
    "        [--seeds S1,S2,..]\n"
    "        the paper's seven rigid-target runs (Table 1): summary.csv, test<N>_force.csv,\n"
    "        fig3a.png, fig3b.png, fig4.png, report.md and per-test load maps; --jobs tests\n"
    "        run side by side (default: one per core); a run also stops once its windows\n"
    "        stay at or below F (default 0.01) of the peak for Delta T_arret (0: the\n"
    "        paper's no-force rule alone); --seeds: the bag's seed (default 2009); with\n"
    "        several, one study per seed in DIR/seed<N>, and ensemble.md, ensemble.csv:\n"
    "        each statement's verdict over the seeds, each test's spread; under mpirun -np N\n"
    "        the seeds are spread over the ranks (each the bits of a serial run), rank 0 writes\n"
    "  run FILE.prm|FILE.json [--out DIR] [--target TYPE] [--rate N] [--seed N] [--speed V]\n"
    "        one scene described by a parameter file; --target sets Target/Type ('rigid\n"
    "        plane', 'spring mass', 'modal plate', plate, auto), --rate the DEM steps per\n"
    "        target step, --seed the bag's, --speed the impact speed in m/s (with Units)\n"
    "        (scenes/coupled_plate.prm: the bag on the composite\n"
    "        coupon; a plate run works under mpirun, rank 0 writes); impact.pvd: ParaView's\n"
    "        time series of the grains, the load and the plate, a frame per force window\n"
    "  coupled --out DIR [--scene FILE] [--seeds S1,S2,..] [--jobs N] [--cache-dir D]\n"
    "        the default coupled scene (the test-3 bag on the composite coupon; --scene: another)\n"
    "        on the rigid plane and every rung (spring mass, modal plate, plate), side by side:\n"
    "        summary.csv in N, ms, mm; report.md with auto's criteria; coupling_rungs.png,\n"
    "        ledger.png, pressure.png; one run folder per target; --seeds: every target on each\n"
    "        seed's bag (DIR/seed<N>), and report.md, ensemble.csv with each difference's spread;\n"
    "        under mpirun -np N the runs are spread over the ranks (each the bits of a serial\n"
    "        run; --jobs: runs side by side per rank), rank 0 writes\n"
    "  threshold --out DIR [--scene FILE] [--mode any|delamination|matrix|fibre] [--speeds LO,HI]\n"
    "        [--resolution DV] [--seeds S1,S2,..] [--jobs N] [--target plate|'modal plate']\n"
    "        the lowest impact speed [m/s] at which the mode reaches onset on the full plate\n"
    "        (or the modal rung)\n"
    "        (default scene: the coupled one; speeds 10,80; resolution (HI - LO) / 64), by\n"
    "        bisection on each seed's bag: threshold.csv, report.md, threshold.png, seed<N>/\n"
    "  convergence --out DIR [--scene FILE] [--meshes CXxCYxL,..] [--also CXxCYxLgR,..]\n"
    "        [--reuse DIR] [--seeds S1,S2,..] [--jobs N] [--no-rungs]\n"
    "        the full plate on a sequence of meshes (default: the scene's own, then 1.5 and 2\n"
    "        times as fine in-plane and through the thickness) over the seeds' bags: each\n"
    "        measure's converged value and error, each mesh's and rung's error against it and\n"
    "        its cost (--also: meshes judged beside the sequence, gR: graded R times from the\n"
    "        centre; --reuse: an earlier study's runs of the same files are copied):\n"
    "        report.md, converged.csv, meshes.csv, rungs.csv, convergence.png\n"
    "  build [FILE.prm] --out DIR\n"
    "        build (or rebuild from the cache) the scene's bag: particles.csv, joints.csv, "
    "bag.vtu\n"
    "  sweep --out DIR [--test N] [--dt LIST] [--jobs N]\n"
    "        one paper test at a range of time steps: error of the force history against the\n"
    "        finest run versus wall time, up to where velocity Verlet fails; --jobs runs\n"
    "        side by side (default 1: each wall time measured alone)\n"
    "  bench --out DIR [--tests 3,4] [--threads 1,2] [--radii 9,17,23,40] [--size-steps 3000]\n"
    "        [--size-rounds 3] [--no-lammps]\n"
    "        throughput side by side with LAMMPS (if installed), thread and size scaling\n"
    "        (each size's fastest of the rounds)\n"
    "  parameters\n"
    "        every parameter-file entry with its type, range, default and meaning\n"
    "  plate FILE.prm\n"
    "        the deal.II plate on its own (static, modal, transient); works under mpirun\n"
    "Every DEM command also takes --threads N (default 1; use 2 on a quiet 2-core machine);\n"
    "the results are the same bits for any N. paper, run, coupled and build refuse before\n"
    "any work what surely exceeds this machine's memory or disk, or --max-hours H (default\n"
    "48), naming the entry; --no-limits runs anyway. run (on one rank), paper and coupled\n"
    "take --checkpoint-every N (steps) or Ns (wall seconds): the state is saved in\n"
    "DIR.checkpoint; after a kill or a stop (SIGINT, SIGTERM save it too), `softimpact run\n"
    "--resume DIR` (paper, coupled) continues to the same results, bit for bit.\n";

// The command named `cmd`, run on its arguments; its exit code.
int dispatch(const std::string& cmd, const softimpact::app::Args& args) {
  using namespace softimpact::app;
  if (cmd == "paper")
    return paper_command(args);
  if (cmd == "coupled")
    return coupled_command(args);
  if (cmd == "run")
    return run_command(args);
  if (cmd == "threshold")
    return threshold_command(args);
  if (cmd == "convergence")
    return convergence_command(args);
  if (cmd == "build")
    return build_command(args);
  if (cmd == "sweep")
    return sweep_command(args);
  if (cmd == "bench")
    return bench_command(args);
  if (cmd == "parameters") {
    Options(args, {}, {}, 0);
    std::cout << documented_parameters();
    return 0;
  }
  std::cerr << "softimpact: unknown command '" << cmd
            << "' (allowed: paper, run, coupled, threshold, convergence, build, sweep, bench, "
               "parameters, plate)\n"
            << usage;
  return 2;
}

} // namespace

int main(int argc, char** argv) {
  using namespace softimpact::app;
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
      !std::strcmp(argv[1], "help")) {
    std::cout << usage;
    return argc < 2 ? 2 : 0;
  }
  const std::string cmd = argv[1];
  if (cmd == "plate") {
#ifdef SOFTIMPACT_HAVE_FEM
    return softimpact::fem::plate_command(argc, argv, softimpact::dem::write_text_atomically,
                                          plate_fits_here);
#else
    std::cerr << "softimpact: this build has no deal.II plate (configure with "
                 "SOFTIMPACT_WITH_FEM=ON)\n";
    return 2;
#endif
  }
  const Args args(argv + 2, argv + argc);
  catch_stop_signals();
  stop_with_parent();
  try {
    const int code = dispatch(cmd, args);
    // What a command printed is part of its result: a failed write to standard output (a full
    // disk, a closed pipe) is an error, not a quiet exit 0.
    if (code == 0 && !(std::cout << std::flush)) {
      std::cerr << "softimpact " << cmd << ": cannot write to standard output\n";
      return 1;
    }
    return code;
  } catch (const Stopped& e) {
    std::cerr << "\nsoftimpact " << cmd << ": " << e.what() << "\n";
    return 128 + e.signal;
  } catch (const UsageError& e) {
    std::cerr << "softimpact " << cmd << ": " << e.what() << "\n";
    return 2;
  } catch (const softimpact::dem::InputError& e) {
    std::cerr << "softimpact " << cmd << ": " << e.what() << "\n";
    return 2;
  } catch (const softimpact::dem::Diverged& e) { // a run or a compaction blew up
    std::cerr << "softimpact " << cmd << ": " << e.what() << "\n";
    return 3;
  } catch (const std::invalid_argument& e) {
    std::cerr << "softimpact " << cmd << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    // The last resort: a library's exception (deal.II's banner and stack trace) on one line.
    std::cerr << "softimpact " << cmd << ": error: " << plain(e.what()) << "\n";
    return 1;
  }
}
