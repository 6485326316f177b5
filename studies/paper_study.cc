#include "studies/paper_study.h"

#include "coupling/bags.h"
#include "coupling/progress_line.h"
#include "coupling/pulse.h"
#include "coupling/result_folder.h"
#include "coupling/scene_run.h"
#include "dem/io.h"
#include "studies/paper_tests.h"
#include "studies/plots.h"
#include "studies/side_by_side.h"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <sstream>

namespace softimpact::studies {

using namespace coupling;

Shape shape_of(const coupling::ImpactResult& r) {
  const Pulse p = pulse_of(r.window_time, r.window_force, r.peak_force, 0.0);
  return {p.any ? p.end - r.first_contact : 0.0, p.maxima};
}

std::string stop_label(const coupling::ImpactResult& r) {
  return r.stop == coupling::StopReason::max_steps ? "step cap" : to_string(r.stop);
}

std::map<int, TestMeasures> measures_of(const PaperStudy& study) {
  const auto& shape = study.shapes;
  std::map<int, TestMeasures> m;
  for (const auto& [id, w] : study.rows) {
    const coupling::ImpactResult& r = w.result;
    m[id] = {r.peak_force,   r.t_max,           shape.at(id).pulse,
             r.contact_time, r.incident_energy, shape.at(id).maxima};
  }
  return m;
}

namespace {

std::string report(const PaperStudy& study, double window, const dem::CompactionReport& cube,
                   double wall_total, const coupling::ImpactParameters& stop, int jobs,
                   std::uint64_t seed) {
  const auto& rows = study.rows;
  const auto& shape = study.shapes;
  std::ostringstream o;
  o << std::setprecision(4);

  o << "# Reproduction of French (2009), Table 1, on a rigid target\n\n"
    << "Written by `softimpact paper`. Every number below comes from this run. Times are in "
       "T_c, forces in K_moy r_moy, masses in M_moy; windows of "
    << window << " T_c.\n\n";
  o << "Bag seed " << seed
    << " (radius draws and grid jitter of the cube). Compacted cube: solid fraction "
    << cube.core_solid_fraction << " in its core (" << cube.solid_fraction
    << " over the whole box), " << cube.contacts_per_grain
    << " contacts per grain, mean residual overlap " << cube.mean_overlap << " r_moy, "
    << cube.steps << " compaction steps" << (cube.converged ? "" : " (NOT converged)") << ".\n\n";
  o << "| test | R | v0 | alpha | grains | M_T (ours) | M_T (paper) | diff | E_inc | peak | "
       "t_max | contact | pulse | maxima | rebound v | stop | wall s |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [id, w] : rows) {
    const PaperTest& t = paper_test(id);
    const auto& r = w.result;
    o << "| " << id << " | " << t.radius << " | " << t.speed << " | " << t.alpha << " | "
      << w.particles << " | " << r.total_mass << " | " << t.mass << " | " << std::showpos
      << 100 * (r.total_mass / t.mass - 1) << std::noshowpos << " % | " << r.incident_energy
      << " | " << r.peak_force << " | " << r.t_max << " | " << r.contact_time << " | "
      << shape.at(id).pulse << " | " << shape.at(id).maxima << " | " << r.rebound_velocity << " | "
      << stop_label(r) << " | " << r.wall_seconds << " |\n";
  }
  for (const auto& [id, w] : rows)
    if (const std::string drift = coupling::ledger_drift(w.result, stop.ledger_warning);
        !drift.empty())
      o << "\n**Warning, test " << id << ":** " << drift << ".\n";
  o << "\nDefinitions: *peak* is the largest window force; *t_max* runs from the first contact "
       "to the end of that window; *contact* runs from the first to the last step with any "
       "grain on the target; *pulse* from the first contact to the end of the last window above "
       "2 % of the peak (grains that linger or bounce back after the bag has left make "
       "*contact* long without load); *maxima* counts the local maxima of the windowed curve "
       "above 2 % of the peak; *stop* says how the run ended: *released* (no force at all for "
       "Delta T_arret = "
    << stop.stop_after_release << " T_c), *unloaded* (every window of Delta T_arret at most "
    << 100 * stop.stop_force_fraction
    << " % of the peak; 0 % means the paper's rule alone) or *step cap*. A run that stops "
       "unloaded is the same run, bit for bit, as with the paper's rule up to that point, so "
       "peak, t_max, pulse and maxima are those of the paper's rule unless the load rises "
       "above 2 % of the peak again after the stop (docs/reproduction.md compares both rules); "
       "*contact*, impulse and rebound velocity stop counting there. Whole study: "
    << wall_total << " s of wall time, " << jobs << " test(s) at a time.\n\n";

  o << "## The paper's statements\n\n";
  for (const Statement& st : paper_statements(measures_of(study), window))
    o << st.text << "\n";
  o << "\nA statement that does not hold is reported as such: the model is not tuned to force "
       "it. See docs/reproduction.md for the discussion of the construction choices that govern "
       "each one.\n";
  return o.str();
}

// One test of the study: its scene, its bag and, once run, its row.
struct TestJob {
  int id;
  Scene scene;
  dem::Impactor bag;
  SummaryRow row;
  std::exception_ptr error;
};

std::vector<TestJob> test_jobs(const Scene& base, const std::vector<int>& tests,
                               const dem::CompactedCube& cube) {
  std::vector<TestJob> work;
  for (int id : tests) {
    const PaperTest& t = paper_test(id);
    Scene s = paper_scene(base, id);
    dem::Impactor bag = obtain_impactor(s, &cube);
    std::cerr << "test " << id << ": R = " << t.radius << ", v0 = " << t.speed
              << ", alpha = " << t.alpha << ", " << bag.particles.size() << " grains\n";
    SummaryRow row{
        id, t.radius, t.speed, t.alpha, bag.particles.size(), bag.envelope_count, bag.joints.size(),
        {}};
    work.push_back({id, s, std::move(bag), std::move(row), nullptr});
  }
  return work;
}

// Longest first (grains over speed: slow impacts last longest), so that the short ones fill
// in behind.
std::vector<std::size_t> longest_first(const std::vector<TestJob>& work) {
  std::vector<std::size_t> order(work.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    order[k] = k;
  auto cost = [&](std::size_t k) {
    return work[k].bag.particles.size() / work[k].scene.impact.speed;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost(a) > cost(b); });
  return order;
}

// Each test's run into dir, side by side; a test finished before the command was stopped is
// taken from its checkpoint.
void run_tests(std::vector<TestJob>& work, int jobs, const std::string& dir,
               const Checkpoints& saves, const std::string& name) {
  const std::vector<std::size_t> order = longest_first(work);
  std::mutex log;
  const std::vector<std::exception_ptr> errors =
      run_side_by_side(jobs, order.size(), [&](std::size_t k) {
        TestJob& j = work[order[k]];
        const std::string label = "test " + std::to_string(j.id);
        const std::string prefix = "test" + std::to_string(j.id) + "_";
        const std::string saved = name + "test" + std::to_string(j.id); // its checkpoints
        if (saves.has(saved + ".done")) {
          j.row.result = finished_run(saves, saved, dir);
          return;
        }
        RunFiles files{true, true, prefix, /*progress=*/jobs == 1};
        files.checkpoints = &saves;
        files.checkpoint_name = saved;
        j.row.result = run_impact(j.scene, j.bag, dir, files, label);
        if (saves.on())
          keep_finished_run(saves, saved, dir, prefix, j.row.result);
        if (jobs > 1) {
          std::lock_guard<std::mutex> lock(log);
          std::cerr << label << ": " << j.row.result.steps << " steps, "
                    << j.row.result.wall_seconds << " s\n";
        }
      });
  // The runs were stopped too (those that had started saved their states), or never started.
  saves.stop_runs_if_asked();
  for (std::size_t k = 0; k < order.size(); ++k)
    work[order[k]].error = errors[k];
}

PaperStudy collected(std::vector<TestJob>& work) {
  PaperStudy study;
  for (TestJob& j : work) {
    if (j.error)
      std::rethrow_exception(j.error);
    study.shapes[j.id] = shape_of(j.row.result);
    print_summary(j.row, j.scene.units);
    study.rows[j.id] = std::move(j.row);
  }
  return study;
}

// The paper's figures and every test's load picture (in one call: a start of Python and
// matplotlib costs 0.8 s); returns the figures drawn, for the message.
std::string draw_figures(const std::string& dir, const std::vector<int>& tests) {
  run_plot("plot_paper.py", {dir});
  std::vector<std::string> loads;
  for (int id : tests)
    for (const std::string& a :
         {dir + "/test" + std::to_string(id) + "_rings.csv",
          dir + "/test" + std::to_string(id) + "_loads.png", "test " + std::to_string(id)})
      loads.push_back(a);
  run_plot("plot_loads.py", loads);
  std::string figures;
  for (const char* f : {"fig3a.png", "fig3b.png", "fig4.png"})
    if (std::filesystem::exists(dir + "/" + f))
      figures += std::string(", ") + f; // a figure needs at least one of its tests
  return figures;
}

} // namespace

PaperStudy run_paper_study(const Scene& base, const std::vector<int>& tests, int jobs,
                           const std::string& out, const Checkpoints& saves,
                           const std::string& name) {
  ResultFolder folder(out); // the study replaces `out` once whole
  const std::string& dir = folder.path();
  const double t0 = wall_clock();
  const dem::CompactedCube cube = obtain_cube(base, 23.0, true);
  std::vector<TestJob> work = test_jobs(base, tests, cube);
  run_tests(work, jobs, dir, saves, name);
  PaperStudy study = collected(work);
  std::vector<SummaryRow> list;
  for (auto& [id, w] : study.rows)
    list.push_back(w);
  write_summary_csv(dir + "/summary.csv", list);
  const double total = wall_clock() - t0;
  dem::write_atomically(dir + "/report.md", [&](std::ostream& f) {
    f << report(study, base.impact.window, cube.report, total, base.impact, jobs, base.grains.seed);
  });
  const std::string figures = draw_figures(dir, tests);
  folder.commit();
  std::cout << "paper study: " << study.rows.size() << " tests in " << std::setprecision(3) << total
            << " s (" << jobs << " at a time); wrote " << out << "/summary.csv, report.md"
            << figures << "\n";
  return study;
}

// Every seed's cube (if not cached) and tests: what the study asks of the machine.
std::vector<RunDemand> paper_demand(const Scene& base, const std::vector<int>& tests,
                                    const std::vector<int>& seeds) {
  std::vector<RunDemand> d;
  for (int seed : seeds) {
    Scene s = with_bag_seed(base, seed);
    s.snapshots = false; // the study writes no ParaView series
    for (RunDemand& c : cube_demand(s, 23.0))
      d.push_back(std::move(c));
    for (int id : tests)
      d.push_back(run_demand(paper_scene(s, id), true));
  }
  return d;
}

} // namespace softimpact::studies
