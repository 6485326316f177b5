// The command line as a user meets it: bad input gets a message naming the parameter, a
// non-zero exit and no output; a small scene runs end to end.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int code;
  std::string output; // stdout and stderr together
};

Outcome run_shell(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe))
    out += buf.data();
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

Outcome softimpact(const std::string& args) {
  return run_shell(std::string(SOFTIMPACT_BIN) + " " + args);
}

std::string temp_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("softimpact_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

// The lines of a csv file without the columns named in drop (wall times).
std::vector<std::string> lines_without(const std::string& path,
                                       const std::vector<std::string>& drop) {
  std::ifstream in(path);
  std::vector<std::string> out;
  std::vector<bool> keep;
  for (std::string line; std::getline(in, line);) {
    std::istringstream cells(line);
    std::string kept;
    std::size_t c = 0;
    for (std::string cell; std::getline(cells, cell, ','); ++c) {
      if (keep.size() <= c) // the header decides
        keep.push_back(std::find(drop.begin(), drop.end(), cell) == drop.end());
      if (keep[c])
        kept += cell + ',';
    }
    out.push_back(kept);
  }
  return out;
}

// A small, fast scene: a 9^3 cube and a bag of radius 4, cache and output in dir.
std::string small_scene(const std::string& dir, const std::string& extra_run = "") {
  return "subsection Impactor\n  set Radius = 4\nend\n"
         "subsection Compaction\n  set Grains per side = 9\n  set Cache directory = " +
         dir + "/cache\nend\n" + "subsection Run\n  set Output directory = " + dir + "/out\n" +
         extra_run + "end\n";
}

} // namespace

// A build without the plate (SOFTIMPACT_WITH_FEM=OFF, the sanitizer run) refuses plate
// targets, which other tests check; these need them.
#ifdef SOFTIMPACT_HAVE_PLATE
#define NEEDS_THE_PLATE()
#else
#define NEEDS_THE_PLATE() GTEST_SKIP() << "this build has no deal.II plate"
#endif

TEST(Cli, UnknownEntryIsNamed) {
  const std::string d = temp_dir("unknown");
  const auto r =
      softimpact("run " + write(d + "/s.prm", "subsection Run\n  set Tme step = 1\nend\n"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("Tme step"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Line <2>"), std::string::npos) << r.output;
}

TEST(Cli, OutOfRangeAndWrongTypeNameTheParameterAndTheRange) {
  const std::string d = temp_dir("range");
  auto r = softimpact("run " + write(d + "/s.prm", "subsection Run\n  set Time step = -1\nend\n"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("Time step"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1e-06...10"), std::string::npos) << r.output;
  r = softimpact("run " + write(d + "/t.prm", "subsection Run\n  set Impact speed = fast\nend\n"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("Impact speed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("fast"), std::string::npos) << r.output;
}

TEST(Cli, JsonIsAcceptedAndChecked) {
  const std::string d = temp_dir("json");
  const auto r = softimpact("run " + write(d + "/s.json", R"({"Run": {"Time step": "100"}})"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("Time step"), std::string::npos) << r.output;
}

TEST(Cli, MissingFileAndBadOptionsFailClearly) {
  auto r = softimpact("run /nonexistent/scene.prm");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("cannot open"), std::string::npos) << r.output;
  r = softimpact("paper --outt x");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--outt"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--out VALUE"), std::string::npos) << r.output;
  r = softimpact("paper --out x --tests 8");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--tests"), std::string::npos) << r.output;
  r = softimpact("paper --out x --jobs 1.5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--jobs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("whole number"), std::string::npos) << r.output;
  // The bench compares everything with its one-thread run: a list without it is refused
  // before any run (and before its output directory is made).
  const std::string bench_out = temp_dir("bench_threads") + "/out";
  r = softimpact("bench --out " + bench_out + " --threads 2,4 --no-lammps");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--threads"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("2,4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("start with 1"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(bench_out));
  r = softimpact("bench --out " + bench_out + " --threads 1,2,2 --no-lammps");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("1,2,2"), std::string::npos) << r.output;
  // An ensemble lists each seed once; refused before any cube is compacted or directory made.
  const std::string paper_out = temp_dir("paper_seeds") + "/out";
  r = softimpact("paper --out " + paper_out + " --seeds 2009,7,2009");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--seeds"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("2009 twice"), std::string::npos) << r.output;
  r = softimpact("paper --out " + paper_out + " --seeds 3,-1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--seeds"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[0, 2147483647]"), std::string::npos) << r.output; // whole bounds
  EXPECT_FALSE(fs::exists(paper_out));
  const std::string sweep_out = temp_dir("sweep_jobs") + "/out";
  r = softimpact("sweep --out " + sweep_out + " --jobs 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--jobs"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(sweep_out));
  r = softimpact("frobnicate");
  EXPECT_EQ(r.code, 2);
}

TEST(Cli, WindowMustBeAWholeNumberOfSteps) {
  const std::string d = temp_dir("window");
  const auto r =
      softimpact("run " + write(d + "/s.prm", "subsection Run\n  set Time step = 0.3\nend\n"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("Force window"), std::string::npos) << r.output;
}

TEST(Cli, MalformedBagFileNamesTheLineAndWritesNothing) {
  const std::string d = temp_dir("badbag");
  write(d + "/p.csv", "id,x,y,z,radius,mass,stiffness,envelope\n0,0,0,0,1,1,1,0\n1,0,0,3,1,1\n");
  write(d + "/j.csv", "i,j,rest_length\n");
  const std::string prm = "subsection Impactor\n  set Particles file = " + d +
                          "/p.csv\n  set Joints file = " + d + "/j.csv\nend\n" +
                          "subsection Run\n  set Output directory = " + d + "/out\nend\n";
  const auto r = softimpact("run " + write(d + "/s.prm", prm));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("p.csv:3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("expected 8 columns"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/out")) << "output written despite bad input";
}

TEST(Cli, UnstableStepIsRefusedUnlessAllowed) {
  const std::string d = temp_dir("unstable");
  const auto r = softimpact("run " + write(d + "/s.prm", small_scene(d, "  set Time step = 1\n")));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("critical step"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/out/summary.csv"));
}

TEST(Cli, SmallSceneRunsEndToEnd) {
  const std::string d = temp_dir("e2e");
  const std::string prm = write(d + "/s.prm", small_scene(d));
  const auto b = softimpact("build " + prm + " --out " + d + "/bag");
  ASSERT_EQ(b.code, 0) << b.output;
  for (const char* f : {"particles.csv", "joints.csv", "bag.vtu"})
    EXPECT_TRUE(fs::exists(d + "/bag/" + f)) << f;
  const auto r = softimpact("run " + prm);
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"summary.csv", "force.csv", "energy.csv", "rings.csv", "grid.csv"})
    EXPECT_TRUE(fs::exists(d + "/out/" + f)) << f;
  std::ifstream in(d + "/out/summary.csv");
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, "test,R,v0,alpha,n_particles,n_envelope,n_joints,M_T,E_incident,peak_force,"
                    "t_max,contact_time,impulse,target_impulse,momentum_change,rebound_velocity,"
                    "ledger_error,steps,wall_seconds");
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), 18);
  // The cube was cached: a second build reads it instead of compacting again.
  const auto again = softimpact("build " + prm + " --out " + d + "/bag2");
  EXPECT_NE(again.output.find("from cache"), std::string::npos) << again.output;
  // No temporary file is left behind.
  for (const auto& e : fs::directory_iterator(d + "/out"))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

// The cache file of the cube that a first run of the scene `prm` (its cache in d/cache, its
// output in d/out) compacted; empty if the run failed.
static std::string cube_of_a_first_run(const std::string& d, const std::string& prm) {
  const Outcome r = softimpact("run " + prm);
  EXPECT_EQ(r.code, 0) << r.output;
  std::string cube;
  for (const auto& e : fs::directory_iterator(d + "/cache"))
    cube = e.path().string();
  return cube;
}

TEST(Cli, ACubeCacheThatFailsItsChecksIsCompactedAgain) {
  // A cached cube truncated, with a grain moved, with its header broken or without its
  // checksum (an older version's) is reported, compacted again and replaced: the run's results
  // are those of the first run (compaction is deterministic), and the cache file is whole again.
  const std::string d = temp_dir("cache_integrity");
  const std::string prm = write(d + "/s.prm", small_scene(d, "  set Snapshots = false\n"));
  const std::string cube = cube_of_a_first_run(d, prm);
  ASSERT_NE(cube.find("/cube-"), std::string::npos) << cube;
  Outcome r{};
  std::ifstream in(cube);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);)
    lines.push_back(l);
  ASSERT_EQ(lines.size(), 5u + 729u); // format, key, sum, report, column names, 9^3 grains
  const std::string whole = bytes_of(cube), force = bytes_of(d + "/out/force.csv");
  auto join = [](const std::vector<std::string>& v) {
    std::string t;
    for (const std::string& l : v)
      t += l + "\n";
    return t;
  };
  std::vector<std::string> moved = lines, unsummed = lines;
  const std::size_t comma = moved[100].find(',');
  moved[100].insert(comma + 1, "1");    // the grain's x gains a leading digit
  unsummed.erase(unsummed.begin() + 2); // the checksum's line
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"truncated", join({lines.begin(), lines.begin() + 400})},
      {"moved", join(moved)},
      {"header", "# garbage\n" + join({lines.begin() + 1, lines.end()})},
      {"report", join({lines.begin(), lines.begin() + 3}) + "# report garbage\n" +
                     join({lines.begin() + 4, lines.end()})},
      {"older", join(unsummed)}};
  for (const auto& [name, text] : cases) {
    write(cube, text);
    r = softimpact("run " + prm);
    ASSERT_EQ(r.code, 0) << name << ": " << r.output;
    EXPECT_NE(r.output.find("warning: the cache file " + cube), std::string::npos)
        << name << ": " << r.output;
    EXPECT_NE(r.output.find("compacting a cube"), std::string::npos) << name;
    EXPECT_EQ(bytes_of(d + "/out/force.csv"), force) << name;
    EXPECT_EQ(bytes_of(cube), whole) << name;
  }
}

namespace {

// The small scene in physical units (1 mm glass beads, T_c = 1 us) with a Target section.
// A coarse aluminium coupon (6 x 4 cells) as dir/<name>.prm, so that plate runs take seconds;
// extra: more of its file (a Transient section).
std::string coarse_plate(const std::string& dir, const std::string& name = "plate",
                         const std::string& extra = "") {
  return write(dir + "/" + name + ".prm", "subsection Material\n  set Type = isotropic\nend\n"
                                          "subsection Mesh\n  set Cells x = 6\n  set Cells y = "
                                          "4\nend\n" +
                                              extra);
}

std::string target_scene(const std::string& dir, const std::string& target) {
  return small_scene(dir) +
         "subsection Units\n  set Length = 0.001\n  set Mass = 1.0471975511966e-05\n"
         "  set Stiffness = 10471975.511966\nend\nsubsection Target\n" +
         target + "end\n";
}

} // namespace

namespace {

// A csv line's cells, as text (an empty last cell kept).
std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line + ",");
  for (std::string c; std::getline(in, c, ',');)
    cells.push_back(c);
  return cells;
}

// A csv file's columns by name (numbers; an empty cell is NaN).
std::map<std::string, std::vector<double>> csv_columns(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::istringstream head(line);
  for (std::string n; std::getline(head, n, ',');)
    names.push_back(n);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::istringstream cells(line + ",");
    std::string cell;
    for (const std::string& n : names) {
      std::getline(cells, cell, ',');
      columns[n].push_back(cell.empty() ? std::nan("") : std::stod(cell));
    }
  }
  return columns;
}

} // namespace

TEST(Cli, SummaryHoldsTheTargetsImpulseAndTheLedgerOfTheIncidentEnergy) {
  // summary.csv: the spring mass's own impulse equals the bag's momentum change (momentum is
  // conserved through the exchange; 1e-6 of it, the file's 10 digits), the rigid plane keeps
  // none (empty); ledger_error is max |E(t) - E(0)| / E_incident over energy.csv, the one
  // reference of run and coupled (recomputed here from the ledger's columns).
  const std::string d = temp_dir("summary_impulse");
  for (const std::string& target :
       {std::string("  set Type = spring mass\n  set Spring stiffness = "
                    "2e5\n  set Spring mass = 0.002\n"),
        std::string("  set Type = rigid plane\n")}) {
    const auto r =
        softimpact("run " + write(d + "/s.prm", target_scene(d, target)) + " --out " + d + "/out");
    ASSERT_EQ(r.code, 0) << r.output;
    auto summary = csv_columns(d + "/out/summary.csv");
    const double change = summary["momentum_change"].at(0), taken = summary["target_impulse"].at(0);
    if (target.find("spring") != std::string::npos)
      EXPECT_NEAR(taken, change, 1e-6 * std::abs(change));
    else
      EXPECT_TRUE(std::isnan(taken)) << "the rigid plane's cell should be empty";
    auto energy = csv_columns(d + "/out/energy.csv");
    double largest = 0;
    for (double e : energy["total"])
      largest = std::max(largest, std::abs(e - energy["total"].front()));
    EXPECT_NEAR(summary["ledger_error"].at(0), largest / summary["E_incident"].at(0),
                1e-9 + 1e-6 * largest / summary["E_incident"].at(0));
  }
}

namespace {
std::string precise(double x) {
  std::ostringstream o;
  o.precision(17);
  o << x;
  return o.str();
}
} // namespace

TEST(Cli, ALedgerPastItsWarningIsSaidAndPastItsLimitStopsTheRun) {
  // The small bag's own ledger error, with the defaults (no warning: it is far below 1 %).
  const std::string d = temp_dir("ledger_watch");
  auto r = softimpact("run " + write(d + "/a.prm", small_scene(d)));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("warning: the energy ledger"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/out/warnings.txt"));
  const double error = csv_columns(d + "/out/summary.csv")["ledger_error"].at(0);
  ASSERT_GT(error, 0.0);
  // A warning below it: the same run says so while it runs and in its summary, and keeps the
  // warning beside its results.
  r = softimpact(
      "run " +
      write(d + "/w.prm", small_scene(d, "  set Ledger warning = " + precise(0.5 * error) + "\n")));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("impact: warning: the energy ledger drifted by"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("  warning: the energy ledger drifted by"), std::string::npos)
      << r.output;
  EXPECT_NE(bytes_of(d + "/out/warnings.txt").find("(Run/Ledger warning)"), std::string::npos);
  // A limit below its error against the larger of the incident and the initial energy (from
  // energy.csv): stopped as diverged (exit 3), nothing of its own written.
  auto energy = csv_columns(d + "/out/energy.csv");
  const double e0 = energy["total"].front();
  double largest = 0;
  for (double x : energy["total"])
    largest = std::max(largest, std::abs(x - e0));
  const double off = largest / std::max(std::abs(e0), largest / error);
  const std::string e = temp_dir("ledger_limit");
  r = softimpact("run " +
                 write(e + "/l.prm",
                       small_scene(e, "  set Ledger warning = " + precise(0.1 * off) +
                                          "\n  set Ledger limit = " + precise(0.25 * off) + "\n")));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("past Run/Ledger limit"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(e + "/out"));
  // A warning past the limit: refused by name before any work.
  r = softimpact("run " + write(e + "/b.prm", small_scene(e, "  set Ledger warning = 0.5\n"
                                                             "  set Ledger limit = 0.2\n")));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("Run/Ledger warning = 0.5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Run/Ledger limit = 0.2"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(e + "/out"));
}

TEST(Cli, TheDefaultSceneKeepsItsLedgerWithStifferGrainsAndAThinPlateOrSaysItDoesNot) {
  NEEDS_THE_PLATE();
  // The default scene's bag (scenes/coupled_plate.prm, compacted once into this test's cache).
  // 1. Its grains 10 times stiffer on the modal rung: the exchange with the residual
  //    flexibility diverged there; relaxed (coupling/exchange_stability.h), its ledger closes
  //    within 1 % of the incident energy.
  // 2. A 1.5 mm aluminium coupon, whose explicit critical step is just below the DEM step, on
  //    Newmark: the exchange drifts (5.6 % measured), and the run says so, exit 0 with its
  //    numbers, on its output and in warnings.txt.
  // 3. The same coupon on auto: the DEM step cut, the plate explicit at every exchange, the
  //    ledger within 1 % and no warning.
  const std::string d = temp_dir("default_stability");
  const std::string scene =
      std::string("include ") + SOFTIMPACT_SCENES +
      "/coupled_plate.prm\nsubsection Compaction\n  set Cache directory = " + d +
      "/cache\nend\nsubsection Run\n  set Snapshots = false\n"
      "  set Damage = false\nend\n";
  const std::string thin = "subsection Geometry\n  set Thickness = 0.0015\nend\n"
                           "subsection Material\n  set Type = isotropic\nend\n";
  struct Case {
    std::string name, scene;
    bool drifts;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"stiff",
       scene + "subsection Units\n  set Stiffness = 104719755.11966\nend\n"
               "subsection Target\n  set Type = modal plate\nend\n",
       false, "the residual flexibility answered relaxed"},
      {"newmark",
       scene + "subsection Target\n  set Plate file = " +
           write(d + "/newmark.prm", thin + "subsection Transient\n  set Method = newmark\nend\n") +
           "\nend\n",
       true, "warning: the exchange with Newmark's plate drifts"},
      {"auto",
       scene + "subsection Target\n  set Plate file = " + write(d + "/auto.prm", thin) + "\nend\n",
       false, "the plate exchanged at every explicit step"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string out = d + "/" + c.name;
    const auto r =
        softimpact("run " + write(d + "/" + c.name + ".scene.prm", c.scene) + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << r.output;
    const double error = csv_columns(out + "/summary.csv")["ledger_error"].at(0);
    EXPECT_EQ(error > 0.01, c.drifts) << error;
    EXPECT_EQ(r.output.find("warning: the energy ledger drifted") != std::string::npos, c.drifts)
        << r.output;
    EXPECT_EQ(fs::exists(out + "/warnings.txt"), c.drifts);
  }
}

TEST(Cli, APlateThatCannotFitIsRefusedByThePlateCommandBeforeAnyWork) {
  NEEDS_THE_PLATE();
  // 400 x 400 cells, 4 element layers per ply group: Q2 nodes (801 x 801 x (2 L + 1)) x 3
  // components, tens of millions of unknowns at thousands of bytes each (run's estimate for a
  // plate rung): refused at once, by entry, with nothing written; before, it was built until
  // the memory ran out.
  const std::string d = temp_dir("plate_limits");
  const std::string plate =
      write(d + "/p.prm", "subsection Mesh\n  set Cells x = 400\n  set Cells y = "
                          "400\n  set Layers per ply group = 4\nend\n"
                          "subsection Run\n  set Output directory = " +
                              d + "/out\nend\n");
  auto r = softimpact("plate " + plate);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("of memory, and this machine has"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Mesh/Cells x = 400, Cells y = 400"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--no-limits"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/out"));
  r = softimpact("plate " + plate + " --no-limit");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown argument '--no-limit'"), std::string::npos) << r.output;
}

TEST(Cli, DeformableTargetWithoutUnitsIsRefusedBeforeAnyOutput) {
  const std::string d = temp_dir("target_units");
  const auto r =
      softimpact("run " + write(d + "/s.prm",
                                small_scene(d) + "subsection Target\n  set Type = plate\nend\n"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("Target/Type = plate"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Units"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/out"));
}

TEST(Cli, BadTargetChoicesAreNamed) {
  NEEDS_THE_PLATE();
  const std::string d = temp_dir("target_bad");
  const std::string scene = write(d + "/s.prm", target_scene(d, "  set Type = spring mass\n"));
  auto r = softimpact("run " + scene + " --target wood");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--target 'wood'"), std::string::npos) << r.output;
  r = softimpact("run " +
                 write(d + "/p.prm", target_scene(d, "  set Type = plate\n  set Plate file = " + d +
                                                         "/missing.prm\n")));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("Target/Plate file"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/out"));
}

TEST(Cli, SpringMassRunWritesTheDeflectionAndRefusesAnUnstableRate) {
  const std::string d = temp_dir("target_spring");
  const std::string scene =
      write(d + "/s.prm", target_scene(d, "  set Type = spring mass\n  set Spring stiffness = "
                                          "2e5\n  set Spring mass = 0.002\n"));
  // A rate of 100 DEM steps (10 T_c) is far past the exchange's stable range.
  auto r = softimpact("run " + scene + " --rate 100");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("allowed Target/Coupling rate <="), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/out"));
  r = softimpact("run " + scene);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("target: spring mass"), std::string::npos) << r.output;
  std::ifstream in(d + "/out/deflection.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "t,w,t_s,w_m");
  double largest = 0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    for (int c = 0; c < 2 && std::getline(row, cell, ','); ++c)
      if (c == 1)
        largest = std::max(largest, std::stod(cell));
  }
  EXPECT_GT(largest, 0.0); // the bag pushed the plane down
}

namespace {
// The test's own shell (popen) needs the argument quoted; softimpact must not need it.
std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s)
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
} // namespace

TEST(Cli, SceneFilesThatOverflowedTheStackAreRefused) {
  // Each of these ended in a segmentation fault (deal.II follows includes, boost reads JSON,
  // both by recursion): now a one-line message and exit 2, before any output.
  const std::string d = temp_dir("stack");
  const std::string self = write(d + "/self.prm", "include " + d + "/self.prm\n");
  write(d + "/a.prm", "# a comment\ninclude " + d + "/b.prm\n");
  write(d + "/b.prm", "  include   " + d + "/a.prm  # back\n");
  std::string deep_object, deep_array = "{\"Run\": ";
  for (int k = 0; k < 100000; ++k)
    deep_object += "{\"a\": ";
  deep_object += "1" + std::string(100000, '}');
  deep_array += std::string(100000, '[') + std::string(100000, ']') + "}";
  write(d + "/object.json", deep_object);
  write(d + "/array.json", deep_array);
  // A value over two lines would smuggle an entry of its own into the scene.
  write(d + "/smuggle.json",
        "{\"Run\": {\"Output directory\": \"" + d + "/out\\nset Time step = 5\"}}");
  fs::create_directories(d + "/folder.prm");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {self, "includes itself"},
      {d + "/a.prm", "includes itself"},
      {d + "/object.json", "nested deeper than 32"},
      {d + "/array.json", "nested deeper than 32"},
      {d + "/smuggle.json", "spans several lines"},
      {d + "/folder.prm", "is a directory"}};
  for (const auto& [file, says] : cases) {
    const auto r = softimpact("run " + file + " --out " + d + "/out");
    EXPECT_EQ(r.code, 2) << file << ": " << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << file << ": " << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos) << file << ": " << r.output;
    EXPECT_FALSE(fs::exists(d + "/out")) << file;
  }
  // An include without a cycle is read as deal.II reads it: the included scene runs, into
  // its own output directory.
  write(d + "/bag.prm", small_scene(d));
  const auto r = softimpact("run " + write(d + "/top.prm", "include " + d + "/bag.prm\n"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d + "/out/summary.csv"));
}

TEST(Cli, ParametersPrintEachEntrysTypeAndRangeAndReadBack) {
  // `softimpact parameters` says it lists every entry's meaning, type, range and default:
  // each `set` line follows its "# allowed:" line, and the listing is a scene file that reads
  // back (here with the small scene's entries after it, so that it runs quickly).
  const std::string d = temp_dir("parameters");
  const auto r = softimpact("parameters");
  ASSERT_EQ(r.code, 0) << r.output;
  std::istringstream in(r.output);
  std::string previous;
  int entries = 0;
  for (std::string line; std::getline(in, line); previous = line)
    if (line.find("set ") != std::string::npos && line.find(" = ") != std::string::npos) {
      ++entries;
      EXPECT_NE(previous.find("# allowed: ["), std::string::npos) << line;
    }
  EXPECT_GE(entries, 30); // every section listed (40 entries when written)
  EXPECT_NE(r.output.find("[Double 1e-06...10 (inclusive)]"), std::string::npos); // Time step
  const auto run = softimpact("run " + write(d + "/p.prm", r.output + small_scene(d)));
  EXPECT_EQ(run.code, 0) << run.output;
}

TEST(Cli, HostileOutputPathRunsNothing) {
  const std::string d = temp_dir("hostile");
  const std::string out = d + "/o'; touch " + d + "/pwned; echo '$(touch " + d + "/pwned2)";
  const auto r =
      softimpact("run " + write(d + "/s.prm", small_scene(d)) + " --out " + shell_quoted(out));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out + "/summary.csv"));
  EXPECT_FALSE(fs::exists(d + "/pwned"));
  EXPECT_FALSE(fs::exists(d + "/pwned2"));
}

TEST(Cli, AutoPrintsItsCriteriaAndPicksTheRigidPlaneForASmallBag) {
  NEEDS_THE_PLATE();
  // An R = 4 bag (about 1 g) on the default 4 mm coupon: a small-mass impact whose rigid-plane
  // error against the plate's point impedance is about 1 %, within a 5 % tolerance.
  const std::string d = temp_dir("target_auto");
  auto r = softimpact("run " + write(d + "/s.prm", target_scene(d, "  set Type = auto\n"
                                                                   "  set Tolerance = 0.05\n")));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("Olsson's mass ratio"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("small-mass"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("auto: picks rigid plane"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(d + "/out/summary.csv"));
  EXPECT_FALSE(fs::exists(d + "/out/damage.csv")); // the rigid plane has no plies
  // At 0.1 % no lighter rung is expected within: auto picks the full plate (a coarse
  // aluminium coupon, for speed), whose damage is watched as when the scene names it.
  fs::remove_all(d + "/out");
  r = softimpact("run " + write(d + "/p.prm", target_scene(d, "  set Type = auto\n"
                                                              "  set Tolerance = 0.001\n"
                                                              "  set Plate file = " +
                                                                  coarse_plate(d) + "\n")));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("auto: picks plate"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(d + "/out/damage.csv")) << r.output;
  EXPECT_TRUE(fs::exists(d + "/out/onset.csv"));
  r = softimpact("run " +
                 write(d + "/t.prm", target_scene(d, "  set Type = auto\n  set Tolerance = 0\n")));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("Tolerance"), std::string::npos) << r.output;
}

TEST(Cli, CoupledRunsEveryTargetSideBySideAndSummarisesInPhysicalUnits) {
  NEEDS_THE_PLATE();
  // A small bag on a coarse aluminium coupon, so that every rung runs in seconds.
  const std::string d = temp_dir("coupled");
  const std::string plate = coarse_plate(d);
  const std::string scene =
      write(d + "/s.prm", target_scene(d, "  set Plate file = " + plate + "\n"));
  auto r =
      softimpact("coupled --out " + d + "/out --scene " + scene + " --cache-dir " + d + "/cache");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("auto: picks"), std::string::npos) << r.output;
  std::ifstream in(d + "/out/summary.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.substr(0, 40), "target,peak_force_N,t_max_ms,pulse_ms,im");
  std::vector<std::string> targets;
  std::vector<double> deflection;
  std::vector<unsigned long> dofs;
  double worst_ledger = 0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::vector<std::string> cells;
    for (std::string c; std::getline(row, c, ',');)
      cells.push_back(c);
    ASSERT_EQ(cells.size(), 12u) << line;
    targets.push_back(cells[0]);
    deflection.push_back(std::stod(cells[5]));
    // Newtons are K_moy r_moy = 1.0471975511966e7 N/m x 1e-3 m per force unit, the scene's
    // units (the summary keeps 8 digits).
    EXPECT_NEAR(std::stod(cells[1]) / std::stod(cells[10]) / 10471.975511966, 1.0, 1e-6) << line;
    dofs.push_back(std::stoul(cells[8]));
    worst_ledger = std::max(worst_ledger, std::stod(cells[6]));
  }
  EXPECT_EQ(targets,
            (std::vector<std::string>{"rigid plane", "spring mass", "modal plate", "plate"}));
  EXPECT_EQ(deflection.at(0), 0.0); // the rigid plane does not move
  // Unknowns: none, the spring's one, the kept modes, and the plate's: Q2 on 6 x 4 cells in
  // the plane (8 x 6 on the coupon beyond the window) and one element layer, three
  // components on each of its 17 x 13 x 3 nodes.
  ASSERT_EQ(dofs.size(), 4u);
  EXPECT_EQ(dofs[0], 0u);
  EXPECT_EQ(dofs[1], 1u);
  EXPECT_GT(dofs[2], 0u);
  EXPECT_EQ(dofs[3], 3u * 17 * 13 * 3);
  for (std::size_t k = 1; k < deflection.size(); ++k)
    EXPECT_GT(deflection[k], 0.0) << targets[k];
  EXPECT_TRUE(fs::exists(d + "/out/report.md"));
  EXPECT_TRUE(fs::exists(d + "/out/plate/deflection.csv"));
  // The report's damage section: the full plate's onset.csv, a row per mode of the coupon.
  const std::string report = bytes_of(d + "/out/report.md");
  // A warning section exactly when a ledger (summary.csv's) is past 1 % of the incident energy.
  EXPECT_EQ(report.find("## Warning: energy ledgers past 0.01") != std::string::npos,
            worst_ledger > 0.01)
      << report;
  const std::size_t damage = report.find("## What the impact does to the plate");
  ASSERT_NE(damage, std::string::npos) << report;
  for (const char* mode : {"| von_mises | no |", "| max_principal | no |"})
    EXPECT_NE(report.find(mode, damage), std::string::npos) << mode << "\n" << report;
  for (const char* f : {"plate_force.csv", "plate_deflection.csv", "plate_ledger.csv",
                        "rigid_plane_force.csv", "rigid_plane_ledger.csv"})
    EXPECT_TRUE(fs::exists(d + "/out/" + f)) << f;
  EXPECT_FALSE(fs::exists(d + "/out/rigid_plane_deflection.csv"));
  // A scene that a target refuses (a coupling rate far past the stable range): exit 2 with
  // the child's message, and no folder, not even a partial one.
  r = softimpact("coupled --out " + d + "/none --scene " +
                 write(d + "/r.prm", target_scene(d, "  set Plate file = " + plate +
                                                         "\n  set Coupling rate = 100\n")));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("Target/Coupling rate"), std::string::npos) << r.output;
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find("none"), std::string::npos) << e.path();
  // Refused before any output: a scene that is not there, one without physical units.
  r = softimpact("coupled --out " + d + "/none --scene " + d + "/missing.prm");
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(d + "/none"));
  r = softimpact("coupled --out " + d + "/none --scene " + write(d + "/u.prm", small_scene(d)));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("Units"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/none"));
}

namespace {

// The files a .pvd collection lists, in order.
std::vector<std::string> pvd_files(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);)
    if (const std::size_t a = line.find("file=\""); a != std::string::npos)
      out.push_back(line.substr(a + 6, line.find('"', a + 6) - a - 6));
  return out;
}

// The numbers of an ASCII .vtu's DataArray called name.
std::vector<double> vtu_array(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  const std::size_t a = all.find("Name=\"" + name + "\"");
  if (a == std::string::npos)
    return {};
  std::istringstream values(all.substr(all.find('>', a) + 1));
  std::vector<double> out;
  for (double x; values >> x;)
    out.push_back(x);
  return out;
}

} // namespace

// A run's ParaView series (dir/impact.pvd): a frame per window, each file the pvd lists is
// there, every frame holds every one of the bag's `grains`, and each window's load grid carries
// the force history's window force (in N: the default coupled scene's force unit).
static void expect_a_frame_per_window(const std::string& dir, std::size_t grains) {
  const std::vector<std::string> frames = pvd_files(dir + "/impact.pvd");
  std::ifstream force(dir + "/force.csv");
  std::string line;
  std::getline(force, line);
  std::vector<double> window_force;
  while (std::getline(force, line))
    window_force.push_back(std::stod(line.substr(line.find(',') + 1)) * 10471.975511966);
  int loads = 0;
  for (const std::string& f : frames) {
    ASSERT_TRUE(fs::exists(dir + "/" + f)) << f;
    const std::vector<double> grid = vtu_array(dir + "/" + f, "force");
    if (f.find("grains_") != std::string::npos) {
      EXPECT_EQ(grid.size(), 3 * grains) << f; // a force vector per grain
    }
    if (f.find("load_") == std::string::npos)
      continue;
    const std::size_t k = std::stoul(f.substr(f.find("load_") + 5, 4));
    ASSERT_LT(k, window_force.size());
    double sum = 0;
    for (double x : grid)
      sum += x;
    EXPECT_NEAR(sum, window_force[k], 1e-6 * window_force[k] + 1e-9) << f;
    ++loads;
  }
  EXPECT_GE(loads, 3);
}

TEST(Cli, CoupledOverSeedsKeepsEachBagAndItsSerialRun) {
  NEEDS_THE_PLATE();
  // Two bags of the small scene: each seed's outputs in its own folder, one ensemble row per
  // seed and target, and each row the same bits as that bag run alone with `run --seed`.
  const std::string d = temp_dir("coupled_seeds");
  const std::string plate = coarse_plate(d);
  const std::string scene =
      write(d + "/s.prm", target_scene(d, "  set Plate file = " + plate + "\n"));
  auto r = softimpact("coupled --out " + d + "/out --scene " + scene + " --seeds 3,4 --jobs 2");
  ASSERT_EQ(r.code, 0) << r.output;
  // The cold cache's two cubes compacted side by side (checked below against one alone).
  EXPECT_NE(r.output.find("compacting 2 cubes, 2 at a time"), std::string::npos) << r.output;
  for (const char* f : {"report.md", "ensemble.csv", "criteria.csv", "seed3/summary.csv",
                        "seed4/summary.csv", "seed4/plate/deflection.csv"})
    EXPECT_TRUE(fs::exists(d + "/out/" + f)) << f;
  std::ifstream in(d + "/out/ensemble.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.substr(0, 32), "seed,target,peak_force_N,t_max_m");
  std::map<std::string, double> rigid_peak;
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    const std::size_t a = line.find(','), b = line.find(',', a + 1);
    if (line.substr(a + 1, b - a - 1) == "rigid plane")
      rigid_peak[line.substr(0, a)] = std::stod(line.substr(b + 1));
  }
  EXPECT_EQ(rows, 8);
  // The report compares each rung's loading phase with the full plate's, window by window.
  const std::string report = bytes_of(d + "/out/report.md");
  const std::size_t phase = report.find("## The loading phase");
  ASSERT_NE(phase, std::string::npos) << report;
  EXPECT_NE(report.find("| modal plate | ", phase), std::string::npos) << report;
  EXPECT_NE(report.find("| rigid plane | ", phase), std::string::npos) << report;
  ASSERT_EQ(rigid_peak.size(), 2u);
  EXPECT_NE(rigid_peak["3"], rigid_peak["4"]); // two bags, two histories
  // The same bag alone, its cube compacted alone into a cache of its own: the cube's bytes
  // are those compacted beside another's, and the summary's non-dimensional peak, in N with
  // the scene's units, is the ensemble's.
  r = softimpact("run " + scene + " --seed 4 --target 'rigid plane' --cache-dir " + d +
                 "/alone_cache --out " + d + "/alone");
  ASSERT_EQ(r.code, 0) << r.output;
  int cubes = 0;
  for (const auto& e : fs::directory_iterator(d + "/alone_cache")) {
    ++cubes;
    const std::string beside = d + "/cache/" + e.path().filename().string();
    ASSERT_TRUE(fs::exists(beside)) << beside;
    EXPECT_EQ(bytes_of(e.path().string()), bytes_of(beside)) << beside;
  }
  EXPECT_EQ(cubes, 1);
  std::ifstream s(d + "/alone/summary.csv");
  std::getline(s, line);
  std::getline(s, line);
  std::vector<std::string> cells;
  std::istringstream row(line);
  for (std::string c; std::getline(row, c, ',');)
    cells.push_back(c);
  ASSERT_GT(cells.size(), 9u) << line;
  EXPECT_NEAR(std::stod(cells[9]) * 10471.975511966 / rigid_peak["4"], 1.0, 2e-7) << line;
  expect_a_frame_per_window(d + "/alone", std::stoul(cells[4]));
  // The plate's series names its meshes too; a scene can turn the series off.
  for (const std::string& f : pvd_files(d + "/out/seed4/plate/impact.pvd"))
    EXPECT_TRUE(fs::exists(d + "/out/seed4/plate/" + f)) << f;
  // Each frame: grains, load, the plate's mesh, then its plies' indices (docs/damage.md).
  const std::vector<std::string> plate_series = pvd_files(d + "/out/seed4/plate/impact.pvd");
  ASSERT_GE(plate_series.size(), 4u);
  EXPECT_NE(plate_series[2].find("plate_"), std::string::npos) << plate_series[2];
  EXPECT_NE(plate_series.back().find("damage_plies_"), std::string::npos) << plate_series.back();
  r = softimpact("run " +
                 write(d + "/quiet.prm",
                       target_scene(d, "") + "subsection Run\n  set Snapshots = false\nend\n") +
                 " --out " + d + "/quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(d + "/quiet/impact.pvd"));
  EXPECT_FALSE(fs::exists(d + "/quiet/vtk"));
  // A seed given twice is refused before any output.
  r = softimpact("coupled --out " + d + "/twice --scene " + scene + " --seeds 3,3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("twice"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/twice"));
}

// Values inside each entry's range that no machine here can hold: refused before any work,
// naming the entry, the estimate and the limit (apps/resources.h); --no-limits runs anyway.
TEST(Cli, ScenesThatCannotFitThisMachineAreRefusedBeforeAnyOutput) {
  const std::string d = temp_dir("limits");
  struct Case {
    std::string scene, entry, resource;
  };
  // 1e8 grid cells of 8 bytes in each of the hundreds of windows the contact spans: hundreds
  // of GB. A cube for a bag of radius 1000: about 1e9 grains of a few hundred bytes.
  const std::vector<Case> cases = {
      {"subsection Load map\n  set Cells per side = 10000\nend\n"
       "subsection Run\n  set Force window = 0.1\nend\n",
       "Load map/Cells per side = 10000", "of memory"},
      {"subsection Impactor\n  set Radius = 1000\nend\n", "Impactor/Radius = 1000", "of memory"},
  };
  for (const Case& c : cases) {
    const auto r = softimpact("run " + write(d + "/s.prm", c.scene) + " --out " + d + "/out");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(c.entry), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.resource), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--no-limits"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d + "/out")) << r.output;
  }
  // Compaction holds its cube at 580 to 630 bytes a grain (measured, docs/reliability.md):
  // 400^3 grains need over 28 GB, which a machine of 24 GiB has not (the estimate once took
  // 300 bytes a grain, 19 GB, and let it start).
  double available_kib = 0;
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key; meminfo >> key >> available_kib && key != "MemAvailable:";)
    meminfo.ignore(1 << 10, '\n');
  if (available_kib * 1024 < 28e9) {
    const auto r = softimpact("run " +
                              write(d + "/c.prm", "subsection Compaction\n  set Grains per "
                                                  "side = 400\n  set Cache directory = " +
                                                      d + "/cache\nend\n") +
                              " --out " + d + "/out");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(
        r.output.find("Compaction/Grains per side = 400 (compacting a cube of 6.4e+07 grains"),
        std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(d + "/cache"));
  }
  // The small scene takes seconds: more than a millionth of an hour, which --no-limits lifts.
  const std::string small = write(d + "/small.prm", small_scene(d));
  auto r = softimpact("run " + small + " --max-hours 1e-6");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("of wall time, and --max-hours allows"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/out"));
  r = softimpact("run " + small + " --max-hours 1e-6 --no-limits");
  EXPECT_EQ(r.code, 0) << r.output;
  // A scene that includes a device, and an output path no file system takes.
  r = softimpact("run " + write(d + "/z.prm", "include /dev/zero\n"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/dev/zero' is not a regular file"), std::string::npos) << r.output;
  r = softimpact("run " + small + " --out " + d + "/" + std::string(300, 'x'));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--out = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at most 255 per name"), std::string::npos) << r.output;
}

// A run writes into a stage beside its folder and takes the folder's place in one exchange
// (apps/result_folder.h): killed at any instant, the folder is the previous result, whole;
// the dead run's stage goes with the next run into the same place; a stopped run (SIGTERM)
// removes its own.
TEST(Cli, AKilledOrStoppedRunLeavesThePreviousResultsWhole) {
  const std::string d = temp_dir("killed");
  const std::string out = d + "/out";
  auto r = softimpact("run " + write(d + "/s.prm", small_scene(d)) + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string before = bytes_of(out + "/summary.csv");
  // A bag that never arrives: the step cap (a million steps) ends it, many seconds later.
  const std::string slow = write(d + "/slow.prm", small_scene(d, "  set Impact speed = 0\n"
                                                                 "  set Max steps = 1000000\n"));
  r = run_shell(std::string(SOFTIMPACT_BIN) + " run " + slow + " --out " + out +
                " > /dev/null 2>&1 & pid=$!; for i in $(seq 200); do ls -d " + out +
                ".partial-* > /dev/null 2>&1 && break; sleep 0.1; done; sleep 0.3; "
                "kill -9 $pid; wait $pid; echo killed");
  ASSERT_NE(r.output.find("killed"), std::string::npos) << r.output;
  std::vector<std::string> stages;
  for (const auto& e : fs::directory_iterator(d))
    if (e.path().filename().string().rfind("out.partial-", 0) == 0)
      stages.push_back(e.path().string());
  ASSERT_EQ(stages.size(), 1u) << "the killed run had not staged its folder";
  EXPECT_EQ(bytes_of(out + "/summary.csv"), before);
  EXPECT_TRUE(fs::exists(out + "/force.csv"));
  r = softimpact("run " + d + "/s.prm --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(stages[0])) << "the dead run's stage stayed";
  EXPECT_EQ(bytes_of(out + "/summary.csv").substr(0, 40), before.substr(0, 40));
  // A folder of the user's own files is never replaced.
  fs::create_directories(d + "/mine");
  write(d + "/mine/thesis.tex", "mine");
  r = softimpact("run " + d + "/s.prm --out " + d + "/mine");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("holds files that softimpact did not write"), std::string::npos)
      << r.output;
  EXPECT_EQ(bytes_of(d + "/mine/thesis.tex"), "mine");
  EXPECT_EQ(std::distance(fs::directory_iterator(d + "/mine"), fs::directory_iterator()), 1);
  // SIGTERM (and SIGINT) stop the run between steps: it removes its own stage, says so, and
  // exits with 128 + the signal.
  r = run_shell(std::string(SOFTIMPACT_BIN) + " run " + slow + " --out " + out + " > " + d +
                "/term.log 2>&1 & pid=$!; for i in $(seq 200); do ls -d " + out +
                ".partial-* > /dev/null 2>&1 && break; sleep 0.1; done; sleep 0.3; "
                "kill -TERM $pid; wait $pid; echo \"exit $?\"; cat " +
                d + "/term.log");
  EXPECT_NE(r.output.find("exit 143"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stopped by SIGTERM"), std::string::npos) << r.output;
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().rfind("out.partial-", 0), std::string::npos)
        << e.path() << " stayed";
  EXPECT_EQ(bytes_of(out + "/summary.csv").substr(0, 40), before.substr(0, 40));
}

// Two commands that find the same cube missing compact it side by side: each writes its own
// temporary file and renames it, and compaction is deterministic, so both bags and the one
// cached cube are the same bytes, and no temporary stays.
TEST(Cli, TwoProcessesFillingOneCacheAtOnceGetTheSameCube) {
  const std::string d = temp_dir("cache_race");
  // A 14^3 cube: seconds of compaction, so that both surely find the cache empty.
  const std::string scene =
      write(d + "/s.prm", "subsection Impactor\n  set Radius = 4\nend\n"
                          "subsection Compaction\n  set Grains per side = 14\n"
                          "  set Cache directory = " +
                              d + "/cache\nend\n");
  const std::string build = std::string(SOFTIMPACT_BIN) + " build " + scene + " --out " + d;
  const auto r = run_shell(build + "/a > " + d + "/a.log 2>&1 & pa=$!; " + build + "/b > " + d +
                           "/b.log 2>&1 & pb=$!; wait $pa; echo \"a $?\"; wait $pb; echo \"b $?\"");
  EXPECT_NE(r.output.find("a 0"), std::string::npos) << r.output << bytes_of(d + "/a.log");
  EXPECT_NE(r.output.find("b 0"), std::string::npos) << r.output << bytes_of(d + "/b.log");
  EXPECT_NE(bytes_of(d + "/a.log").find("compacting"), std::string::npos) << "a found it cached";
  EXPECT_NE(bytes_of(d + "/b.log").find("compacting"), std::string::npos) << "b found it cached";
  EXPECT_EQ(bytes_of(d + "/a/particles.csv"), bytes_of(d + "/b/particles.csv"));
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(d + "/cache"))
    files.push_back(e.path().filename().string());
  ASSERT_EQ(files.size(), 1u) << "a temporary stayed beside the cube";
  const auto again = softimpact("build " + scene + " --out " + d + "/c");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("from cache"), std::string::npos) << again.output;
  EXPECT_EQ(bytes_of(d + "/c/particles.csv"), bytes_of(d + "/a/particles.csv"));
}

TEST(Cli, ADivergingRunIsAnErrorAndKeepsThePreviousResults) {
  // A step far past the stability guard, allowed to study the failure: the grains fly off
  // within a few steps. This was a segmentation fault (a grain flung far indexed the load map
  // out of range); now exit 3 with the step and the reason, and no folder of its own.
  const std::string d = temp_dir("diverge");
  for (const char* dt : {"2", "8"}) {
    const std::string scene =
        write(d + "/s.prm", small_scene(d, std::string("  set Time step = ") + dt +
                                               "\n  set Force window = " + dt +
                                               "\n  set Allow unstable time step = true\n"));
    const auto r = softimpact("run " + scene);
    EXPECT_EQ(r.code, 3) << dt << ": " << r.output;
    EXPECT_NE(r.output.find("diverged at step"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d + "/out")) << dt;
  }
  // Into the folder of a good run: its files, the ParaView series among them, stay whole.
  auto r = softimpact("run " + write(d + "/good.prm", small_scene(d)));
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<std::string> frames = pvd_files(d + "/out/impact.pvd");
  ASSERT_FALSE(frames.empty());
  r = softimpact("run " + d + "/s.prm");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_EQ(pvd_files(d + "/out/impact.pvd"), frames);
  for (const std::string& f : frames)
    EXPECT_TRUE(fs::exists(d + "/out/" + f)) << f;
  EXPECT_FALSE(fs::exists(d + "/out/vtk.partial"));
}

namespace {

// Every file under a and b, and whether each is the same bytes in both ("" when all are),
// but the listed csv columns.
std::string differences(const std::string& a, const std::string& b,
                        const std::vector<std::string>& drop,
                        const std::vector<std::string>& skip = {}) {
  std::string diff;
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file())
      continue;
    ++files;
    const std::string rel = fs::relative(e.path(), a).string();
    if (std::find(skip.begin(), skip.end(), e.path().filename().string()) != skip.end() ||
        std::find(skip.begin(), skip.end(), e.path().extension().string()) != skip.end())
      continue;
    const bool csv = e.path().extension() == ".csv";
    const bool same =
        csv ? lines_without(e.path().string(), drop) == lines_without(b + "/" + rel, drop)
            : bytes_of(e.path().string()) == bytes_of(b + "/" + rel);
    if (!same || !fs::exists(b + "/" + rel))
      diff += rel + " differs; ";
  }
  for (const auto& e : fs::recursive_directory_iterator(b))
    files -= e.is_regular_file() ? 1 : 0;
  if (files != 0)
    diff += "not the same files in both";
  return diff;
}

} // namespace

TEST(Cli, AKilledRunResumesToTheBitsOfTheUninterruptedRun) {
  // --checkpoint-every saves the run's whole state beside its output; killed (SIGKILL, at a
  // step the test hook names) and resumed, the run writes every file of the run that was
  // never stopped, the ParaView series among them, byte for byte (wall times apart).
  const std::string d = temp_dir("resume");
  const std::string scene = write(d + "/s.prm", small_scene(d));
  auto r = softimpact("run " + scene + " --out " + d + "/whole");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string out = d + "/out";
  r = run_shell("SOFTIMPACT_TEST_KILL_AT_STEP=2500 " + std::string(SOFTIMPACT_BIN) + " run " +
                scene + " --out " + out + " --checkpoint-every 1000");
  ASSERT_NE(r.code, 0) << r.output;
  ASSERT_TRUE(fs::exists(out + ".checkpoint/run.state")) << r.output;
  EXPECT_FALSE(fs::exists(out));
  // A frame whose write the kill cut short leaves its temporary beside the whole frames: the
  // resumed series takes whole frames only (the file lists below are compared).
  ASSERT_TRUE(fs::is_directory(out + ".checkpoint/run.vtk"));
  write(out + ".checkpoint/run.vtk/grains_0001.vtu.tmp.99999", "");
  // A fresh start over an unfinished checkpoint is refused, and says how to go on.
  r = softimpact("run " + scene + " --out " + out + " --checkpoint-every 1000");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("softimpact run --resume " + out), std::string::npos) << r.output;
  // Resumed elsewhere and on two threads: the arguments and the folder are the checkpoint's.
  r = run_shell("cd / && " + std::string(SOFTIMPACT_BIN) + " run --resume " + out + " --threads 2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(differences(d + "/whole", out, {"wall_seconds"}), "");
  EXPECT_FALSE(fs::exists(out + ".checkpoint")) << "a finished run keeps no checkpoint";
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();

  // SIGTERM saves a last state and keeps it, and says how to resume; the run resumed by
  // steps of wall time ends as the uninterrupted one too.
  const std::string slow =
      write(d + "/slow.prm", small_scene(d, "  set Impact speed = 0.00001\n"
                                            "  set Max steps = 400000\n"
                                            "  set Stop time after release = 1000000\n"
                                            "  set Snapshots = false\n"));
  r = softimpact("run " + slow + " --out " + d + "/slow_whole");
  ASSERT_EQ(r.code, 0) << r.output;
  r = run_shell(std::string(SOFTIMPACT_BIN) + " run " + slow + " --out " + out +
                " --checkpoint-every 1000 > " + d +
                "/term.log 2>&1 & pid=$!; for i in "
                "$(seq 2400); do test -f " +
                out +
                ".checkpoint/run.state && break; sleep "
                "0.05; done; kill -TERM $pid; wait $pid; echo \"exit $?\"; cat " +
                d + "/term.log");
  EXPECT_NE(r.output.find("exit 143"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("continue with `softimpact run --resume " + out + "`"), std::string::npos)
      << r.output;
  ASSERT_TRUE(fs::exists(out + ".checkpoint/run.state"));
  r = softimpact("run --resume " + out + " --checkpoint-every 1s");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(differences(d + "/slow_whole", out, {"wall_seconds"}), "");

  // On a plane on a spring, exchanged every 3 steps (a kill between two of its steps): its
  // deflection history too.
  const std::string spring =
      write(d + "/spring.prm", target_scene(d, "  set Type = spring mass\n  set Spring "
                                               "stiffness = 2e5\n  set Spring mass = 0.002\n"
                                               "  set Coupling rate = 3\n"));
  r = softimpact("run " + spring + " --out " + d + "/spring_whole");
  ASSERT_EQ(r.code, 0) << r.output;
  r = run_shell("SOFTIMPACT_TEST_KILL_AT_STEP=2501 " + std::string(SOFTIMPACT_BIN) + " run " +
                spring + " --out " + out + " --checkpoint-every 1000");
  ASSERT_NE(r.code, 0) << r.output;
  r = softimpact("run --resume " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out + "/deflection.csv"));
  EXPECT_EQ(differences(d + "/spring_whole", out, {"wall_seconds"}), "");
}

TEST(Cli, ResumesThatCannotContinueAreRefusedByName) {
  const std::string d = temp_dir("resume_refused");
  const std::string scene = write(d + "/s.prm", small_scene(d));
  const std::string out = d + "/out";
  auto r = run_shell("SOFTIMPACT_TEST_KILL_AT_STEP=1500 " + std::string(SOFTIMPACT_BIN) + " run " +
                     scene + " --out " + out + " --checkpoint-every 1000");
  ASSERT_TRUE(fs::exists(out + ".checkpoint/run.state")) << r.output;
  const struct {
    std::string args, says;
  } cases[] = {
      {"run --resume " + out + " --seed 3", "'--seed' cannot be given with it"},
      {"run --resume " + d + "/nowhere", "there is no checkpoint to continue"},
      {"run --resume", "--resume needs the output folder"},
      {"paper --resume " + out, "is of `softimpact run`, not of `softimpact paper`"},
      {"run " + scene + " --out " + d + "/x --checkpoint-every 1.5", "--checkpoint-every '1.5'"},
      {"run " + scene + " --out " + d + "/x --checkpoint-every 0s", "--checkpoint-every '0s'"},
  };
  for (const auto& c : cases) {
    r = softimpact(c.args);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << ": " << r.output;
  }
  // A state cut short or edited fails its checksum: refused, and kept for the user to see.
  const std::string state = bytes_of(out + ".checkpoint/run.state");
  write(out + ".checkpoint/run.state", state.substr(0, state.size() - 1));
  r = softimpact("run --resume " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("does not match its checksum"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::exists(out + ".checkpoint/run.state"));
}

TEST(Cli, AWriteThatFailsNamesItsFileAndTheBytesItNeeded) {
  // A checkpoint that cannot be written (here a file-size limit, EFBIG, as a full disk gives
  // ENOSPC on the same path) stops the run, naming the file and the bytes it needed: those of
  // the same state saved whole by a run killed later (its save at step 2000; the limit lets
  // the smaller one at step 1000 through).
  const std::string d = temp_dir("write_fails");
  const std::string scene = write(d + "/s.prm", small_scene(d, "  set Snapshots = false\n"));
  auto saved_size = [&](const std::string& kill_at, const std::string& out) {
    const auto k =
        run_shell("SOFTIMPACT_TEST_KILL_AT_STEP=" + kill_at + " " + std::string(SOFTIMPACT_BIN) +
                  " run " + scene + " --out " + out + " --checkpoint-every 1000");
    EXPECT_TRUE(fs::exists(out + ".checkpoint/run.state")) << k.output;
    return fs::exists(out + ".checkpoint/run.state") ? fs::file_size(out + ".checkpoint/run.state")
                                                     : 0;
  };
  const auto first = saved_size("1500", d + "/a"), needed = saved_size("2500", d + "/b");
  const auto blocks = (first + needed) / 2 / 512; // ulimit -f counts blocks of 512 bytes
  ASSERT_LT(first, blocks * 512);
  ASSERT_GT(needed, blocks * 512);
  // SIGXFSZ ignored, so that the write fails instead of killing the process.
  const auto r = run_shell("trap '' XFSZ; ulimit -f " + std::to_string(blocks) + "; " +
                           std::string(SOFTIMPACT_BIN) + " run " + scene + " --out " + d +
                           "/out --checkpoint-every 1000");
  EXPECT_NE(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("cannot write '" + d +
                          "/out.checkpoint/run.state': File too large "
                          "(the file needed " +
                          std::to_string(needed) + " bytes; its disk has "),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(d + "/out"));
}

TEST(Cli, ATamperedCheckpointIsRefusedByNameAndTheWholeOneResumes) {
  // A checkpoint is bound to the bytes of what its command reads: the scene's copy in the
  // folder, the files the scene names (here the bag's particles and joints), each state keyed
  // on the SHA-256 of all that. An edited copy, an edited input, a state of another run and a
  // removed state are each refused by name; put back, the folder resumes to the bits of the run
  // that was never interrupted.
  const std::string d = temp_dir("tamper");
  auto r = softimpact("build " + write(d + "/b.prm", small_scene(d)) + " --out " + d + "/bag");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string loads = "subsection Impactor\n  set Particles file = " + d +
                            "/bag/particles.csv\n  set Joints file = " + d +
                            "/bag/joints.csv\nend\nsubsection Run\n  set Snapshots = false\n";
  const std::string scene = write(d + "/s.prm", loads + "end\n");
  const std::string other = write(d + "/o.prm", loads + "  set Output directory = " + d +
                                                    "/o\n  set Impact speed = 1.01\nend\n");
  r = softimpact("run " + scene + " --out " + d + "/whole");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string out = d + "/out", saved = out + ".checkpoint";
  auto killed = [&](const std::string& prm, const std::string& into) {
    return run_shell("SOFTIMPACT_TEST_KILL_AT_STEP=1500 " + std::string(SOFTIMPACT_BIN) + " run " +
                     prm + " --out " + into + " --checkpoint-every 1000");
  };
  killed(scene, out);
  killed(other, d + "/o");
  ASSERT_TRUE(fs::exists(saved + "/run.state"));
  ASSERT_TRUE(fs::exists(d + "/o.checkpoint/run.state"));
  const std::string copy = bytes_of(saved + "/scene.prm"), state = bytes_of(saved + "/run.state"),
                    grains = bytes_of(d + "/bag/particles.csv");
  auto refused = [&](const std::string& says) {
    const auto x = softimpact("run --resume " + out);
    EXPECT_EQ(x.code, 2) << says << ": " << x.output;
    EXPECT_NE(x.output.find(says), std::string::npos) << x.output;
    EXPECT_FALSE(fs::exists(out));
  };
  write(saved + "/scene.prm", copy + "subsection Run\n  set Impact speed = 2\nend\n");
  refused("'" + saved + "/scene.prm' has changed since the command was checkpointed");
  write(saved + "/scene.prm", copy);
  write(d + "/bag/particles.csv", grains + "# edited\n");
  refused("'" + d + "/bag/particles.csv' has changed since the command was checkpointed");
  write(d + "/bag/particles.csv", grains);
  fs::copy_file(d + "/o.checkpoint/run.state", saved + "/run.state",
                fs::copy_options::overwrite_existing);
  refused("'" + saved + "/run.state' was saved by another run");
  fs::remove(saved + "/run.state");
  refused("the saved state " + saved + "/run.state is missing");
  write(saved + "/run.state", state);
  r = softimpact("run --resume " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(differences(d + "/whole", out, {"wall_seconds"}), "");
}

TEST(Cli, ABagTooLargeForItsCubeIsRefusedByNameBeforeTheCompaction) {
  // A cube of 9 grains per side compacts to a side of about 9 x 1.89 x 1.04 = 17.7 r_moy: a
  // bag of R + e = 21.5 cannot fit whatever the compaction gives, and is refused before it
  // (no cube made); one of R + e = 10 passes that bound and is refused after it, named too.
  const std::string d = temp_dir("bag_too_large");
  auto r =
      softimpact("run " + write(d + "/big.prm",
                                small_scene(d) + "subsection Impactor\n  set Radius = 20\nend\n"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("Impactor/Radius + Shell half width = 21.5"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("Compaction/Grains per side = 9"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/cache")) << "the cube was compacted first";
  r = softimpact("run " + write(d + "/near.prm",
                                small_scene(d) + "subsection Impactor\n  set Radius = 8.5\nend\n"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("does not fit in the compacted cube of Compaction/Grains per side = 9"),
            std::string::npos)
      << r.output;
}

TEST(Cli, RelativePathsInASceneAreTakenFromTheFolderOfTheFileTheyAreWrittenIn) {
  // Includes and the files a scene names are found from the scene's own folder (from an
  // included file's, for its lines), whatever the working folder, and `parameters` says so.
  const std::string d = temp_dir("relative");
  fs::create_directories(d + "/scenes/parts");
  auto r =
      softimpact("build " + write(d + "/b.prm", small_scene(d)) + " --out " + d + "/scenes/bag");
  ASSERT_EQ(r.code, 0) << r.output;
  write(d + "/scenes/parts/bag.prm",
        "subsection Impactor\n  set Particles file = ../bag/particles.csv"
        "  # from parts/\n  set Joints file = ../bag/joints.csv\nend\n");
  const std::string scene = write(
      d + "/scenes/s.prm", "include parts/bag.prm\nsubsection Run\n  set Snapshots = false\nend\n");
  r = run_shell("cd / && " + std::string(SOFTIMPACT_BIN) + " run " + scene + " --out " + d + "/a");
  ASSERT_EQ(r.code, 0) << r.output;
  r = run_shell("cd " + d + "/scenes/parts && " + std::string(SOFTIMPACT_BIN) +
                " run ../s.prm --out " + d + "/b");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(differences(d + "/a", d + "/b", {"wall_seconds"}), "");
  EXPECT_NE(bytes_of(d + "/a/summary.csv").find(","), std::string::npos);
  r = softimpact("parameters");
  EXPECT_NE(r.output.find("is taken\n# from the folder of the file it is written in"),
            std::string::npos)
      << r.output.substr(0, 600);
}

TEST(Cli, APlateRunResumesToTheBitsOfTheUninterruptedRun) {
  // The plate's dynamics go with the run's state: every dof's displacement and velocity (and
  // the modal coordinates), explicit on every DEM step and Newmark every 3 (killed between two
  // of its steps). Its ParaView frames too, which carry no date.
  NEEDS_THE_PLATE();
  const std::string d = temp_dir("resume_plate");
  for (const std::string method : {"explicit", "newmark"}) {
    SCOPED_TRACE(method);
    const std::string plate =
        coarse_plate(d, method, "subsection Transient\n  set Method = " + method + "\nend\n");
    const std::string scene = write(
        d + "/" + method + "_s.prm",
        target_scene(d, "  set Type = plate\n  set Plate file = " + plate +
                            "\n  set Coupling rate = " + (method == "newmark" ? "3" : "1") + "\n"));
    const std::string whole = d + "/" + method + "_whole", out = d + "/" + method;
    auto r = softimpact("run " + scene + " --out " + whole);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("target: plate"), std::string::npos) << r.output;
    r = run_shell("SOFTIMPACT_TEST_KILL_AT_STEP=2503 " + std::string(SOFTIMPACT_BIN) + " run " +
                  scene + " --out " + out + " --checkpoint-every 1000");
    ASSERT_NE(r.code, 0) << r.output;
    ASSERT_TRUE(fs::exists(out + ".checkpoint/run.state"));
    r = softimpact("run --resume " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(fs::exists(out + "/vtk/plate_0003.pvtu"));
    EXPECT_EQ(differences(whole, out, {"wall_seconds"}), "");
  }
}

TEST(Cli, AKilledCoupledRunResumesToTheBitsOfTheUninterruptedOne) {
  // coupled --checkpoint-every: each rung's run saves its own states in the command's
  // checkpoint folder. All four killed at step 2500; one of them then finished by hand; the
  // command resumed takes that one as it is and resumes the three others. Every file the
  // same bytes but the wall times (the summaries' and report.md's) and the runs' logs.
  NEEDS_THE_PLATE();
  const std::string d = temp_dir("resume_coupled");
  const std::string plate = coarse_plate(d);
  const std::string scene =
      write(d + "/s.prm", target_scene(d, "  set Plate file = " + plate + "\n") +
                              "subsection Run\n  set Snapshots = false\nend\n");
  auto r = softimpact("coupled --out " + d + "/whole --scene " + scene);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string out = d + "/out";
  r = run_shell("SOFTIMPACT_TEST_KILL_AT_STEP=2500 " + std::string(SOFTIMPACT_BIN) +
                " coupled --out " + out + " --scene " + scene + " --checkpoint-every 1000");
  ASSERT_NE(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(out));
  std::vector<std::string> stopped;
  for (const auto& e : fs::directory_iterator(out + ".checkpoint/runs"))
    if (e.path().extension() == ".checkpoint")
      stopped.push_back(e.path().stem().string());
  ASSERT_EQ(stopped.size(), 4u);
  r = softimpact("run --resume " + out + ".checkpoint/runs/" + stopped[0]);
  ASSERT_EQ(r.code, 0) << r.output;
  r = softimpact("coupled --resume " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(differences(d + "/whole", out, {"wall_seconds"}, {"report.md", ".log"}), "");
  EXPECT_FALSE(fs::exists(out + ".checkpoint"));
}

namespace {

// Kill steps drawn afresh at each test run (the seed is printed with any failure): a resume
// must give the same bits whichever steps the kills fall on.
std::vector<long> kill_steps(std::mt19937& draw, long last, int count) {
  std::vector<long> steps;
  for (int k = 0; k < count; ++k)
    steps.push_back(std::uniform_int_distribution<long>(1, last)(draw));
  std::sort(steps.begin(), steps.end());
  return steps;
}

} // namespace

TEST(Cli, RunsKilledAtRandomMomentsResumeToTheBitsOfTheUninterruptedRun) {
  // run: killed (SIGKILL) at three random steps, each resume killed again, and once at a
  // random wall-clock moment (mid-write, perhaps), its frames included; then coupled, its
  // runs killed at two random steps. Each time the last resume writes every file of the run
  // that was never stopped, byte for byte (wall times and logs apart).
  const unsigned seed = std::random_device{}();
  SCOPED_TRACE("kill steps drawn with seed " + std::to_string(seed));
  std::mt19937 draw(seed);
  const std::string d = temp_dir("random_kills");
  const std::string scene = write(d + "/s.prm", small_scene(d));
  auto r = softimpact("run " + scene + " --out " + d + "/whole");
  ASSERT_EQ(r.code, 0) << r.output;
  const long steps = static_cast<long>(csv_columns(d + "/whole/summary.csv")["steps"].at(0));
  const std::string out = d + "/out";
  std::string command = "run " + scene + " --out " + out + " --checkpoint-every 700";
  for (long step : kill_steps(draw, steps - 1, 3)) {
    r = run_shell("SOFTIMPACT_TEST_KILL_AT_STEP=" + std::to_string(step) + " " +
                  std::string(SOFTIMPACT_BIN) + " " + command);
    EXPECT_FALSE(fs::exists(out)) << "killed at step " << step << ": " << r.output;
    if (fs::exists(out + ".checkpoint/command"))
      command = "run --resume " + out; // a kill before the first save leaves nothing to resume
  }
  const int ms = std::uniform_int_distribution<int>(50, 1500)(draw);
  r = run_shell(std::string(SOFTIMPACT_BIN) + " " + command + " & pid=$!; sleep " +
                std::to_string(ms / 1000.0) + "; kill -9 $pid; wait $pid; echo \"killed after " +
                std::to_string(ms) + " ms\"");
  if (fs::exists(out + ".checkpoint/command"))
    command = "run --resume " + out;
  if (!fs::exists(out)) { // the run may have finished before the kill
    r = softimpact(command);
    ASSERT_EQ(r.code, 0) << r.output;
  }
  EXPECT_EQ(differences(d + "/whole", out, {"wall_seconds"}), "");
  EXPECT_FALSE(fs::exists(out + ".checkpoint"));

#ifdef SOFTIMPACT_HAVE_PLATE
  const std::string plate = coarse_plate(d);
  const std::string coupled =
      write(d + "/c.prm", target_scene(d, "  set Plate file = " + plate + "\n") +
                              "subsection Run\n  set Snapshots = false\nend\n");
  r = softimpact("coupled --out " + d + "/coupled_whole --scene " + coupled);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string into = d + "/coupled";
  command = "coupled --out " + into + " --scene " + coupled + " --checkpoint-every 700";
  for (long step : kill_steps(draw, steps - 1, 2)) {
    r = run_shell("SOFTIMPACT_TEST_KILL_AT_STEP=" + std::to_string(step) + " " +
                  std::string(SOFTIMPACT_BIN) + " " + command);
    if (fs::exists(into + ".checkpoint/command"))
      command = "coupled --resume " + into;
  }
  r = softimpact(command);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(differences(d + "/coupled_whole", into, {"wall_seconds"}, {"report.md", ".log"}), "");
  EXPECT_FALSE(fs::exists(into + ".checkpoint"));
#endif
}

TEST(Cli, AStoppedCoupledCommandStopsEveryRunAndStartsNoOther) {
  // SIGTERM to coupled reaches the runs of both its threads (the signal interrupts one), and
  // no run starts after it: the two costliest rungs (plate, modal) had started, each saves its
  // state and stops; the spring mass and the rigid plane never start. Each run alone would
  // take tens of seconds (a bag at 1e-5 of the speed, 400 000 steps).
  NEEDS_THE_PLATE();
  const std::string d = temp_dir("stop_coupled");
  const std::string plate = coarse_plate(d);
  const std::string scene =
      write(d + "/s.prm", target_scene(d, "  set Plate file = " + plate + "\n") +
                              "subsection Run\n  set Impact speed = 0.00001\n"
                              "  set Max steps = 400000\n  set Snapshots = false\nend\n");
  const std::string out = d + "/out", runs = out + ".checkpoint/runs";
  const auto r =
      run_shell(std::string(SOFTIMPACT_BIN) + " coupled --out " + out + " --scene " + scene +
                " --jobs 2 --checkpoint-every 1000 > " + d +
                "/term.log 2>&1 & pid=$!; for i in $(seq 1200); do test $(ls -d " + runs +
                "/*.checkpoint 2> /dev/null | wc -l) = 2 && break; sleep 0.05; "
                "done; sleep 0.5; kill -TERM $pid; wait $pid; echo \"exit $?\"; cat " +
                d + "/term.log");
  EXPECT_NE(r.output.find("exit 143"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stopped by SIGTERM"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  std::vector<std::string> started;
  for (const auto& e : fs::directory_iterator(runs)) {
    const std::string name = e.path().stem().string(); // seed<N>_<rung>
    if (e.path().extension() == ".checkpoint")
      started.push_back(name.substr(name.find('_') + 1));
    EXPECT_FALSE(fs::exists(e.path() / "summary.csv")) << e.path() << " ran to its end";
  }
  std::sort(started.begin(), started.end());
  EXPECT_EQ(started, (std::vector<std::string>{"modal_plate", "plate"})) << r.output;
}

TEST(Cli, CoupledWithoutTheProgramBesideItStopsBeforeAnyOutput) {
  // coupled starts each run as the softimpact program beside itself: a copy under another
  // name, alone in its folder, has none, and says so before it writes anything.
  const std::string d = temp_dir("coupled_alone");
  const std::string lone = d + "/si";
  fs::copy_file(SOFTIMPACT_BIN, lone);
  const std::string scene = write(d + "/s.prm", target_scene(d, ""));
  const Outcome r = run_shell(lone + " coupled --out " + d + "/out --scene " + scene);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(d + "/softimpact, which is not there"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/out"));
}

#if defined(SOFTIMPACT_MPIEXEC)
TEST(Cli, APlateRunOnSeveralRanksRefusesCheckpointsBeforeAnyWork) {
  // Its dofs are spread over the ranks: not saved yet, and said so.
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  const std::string d = temp_dir("resume_plate_ranks");
  const std::string scene = write(d + "/s.prm", target_scene(d, "  set Type = plate\n"));
  const auto r =
      run_shell(std::string(SOFTIMPACT_MPIEXEC) + " -np 2 --oversubscribe " + SOFTIMPACT_BIN +
                " run " + scene + " --out " + d + "/out --checkpoint-every 100");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("run it on one rank"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/out"));
  EXPECT_FALSE(fs::exists(d + "/out.checkpoint"));
}

TEST(Cli, CoupledOnTwoRanksGivesEachBagTheBitsOfTheSerialRun) {
  // mpirun -np 2 spreads the (seed, target) runs over the ranks; every number of the ensemble
  // and of each bag's folder is the serial call's, but the wall times, and rank 0 alone
  // writes them. A run one rank refuses stops both and leaves nothing.
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  const std::string d = temp_dir("coupled_ranks");
  const std::string plate = coarse_plate(d);
  const std::string scene =
      write(d + "/s.prm", target_scene(d, "  set Plate file = " + plate + "\n") +
                              "subsection Run\n  set Snapshots = false\nend\n");
  const std::string mpi = std::string(SOFTIMPACT_MPIEXEC) + " -np 2 --oversubscribe ";
  auto r = softimpact("coupled --out " + d + "/serial --scene " + scene + " --seeds 3,4");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string cmd = "coupled --out " + d + "/ranks --scene " + scene + " --seeds 3,4";
  r = run_shell(mpi + SOFTIMPACT_BIN + " " + cmd);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("8 runs on 2 ranks"), std::string::npos) << r.output;
  for (const char* f : {"ensemble.csv", "seed3/summary.csv", "seed4/summary.csv"})
    EXPECT_EQ(lines_without(d + "/serial/" + f, {"wall_seconds"}),
              lines_without(d + "/ranks/" + f, {"wall_seconds"}))
        << f;
  for (const char* f : {"criteria.csv", "seed3/plate/force.csv", "seed4/plate/deflection.csv",
                        "seed4/modal_plate/energy.csv", "seed3/rigid_plane/force.csv"})
    EXPECT_EQ(bytes_of(d + "/serial/" + f), bytes_of(d + "/ranks/" + f)) << f;
  // A coupling rate past the exchange's stable range: the deformable rungs' runs refuse it,
  // on whichever rank they run.
  const std::string bad = write(d + "/bad.prm", target_scene(d, "  set Plate file = " + plate +
                                                                    "\n  set Coupling rate = "
                                                                    "400\n"));
  r = run_shell(mpi + SOFTIMPACT_BIN + " coupled --out " + d + "/bad --scene " + bad);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("Coupling rate"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/bad"));
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
}

TEST(Cli, PaperOnTwoRanksGivesEachBagTheBitsOfTheSerialRun) {
  // paper --seeds on two ranks: each rank compacts its bags' cubes into one cache and runs
  // their studies; rank 0 writes the ensemble, the same bytes as a serial call's on that cache.
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  const std::string d = temp_dir("paper_ranks");
  const std::string args = " paper --tests 4,7 --seeds 5,6 --cache-dir " + d + "/cache --out ";
  auto r = run_shell(std::string(SOFTIMPACT_MPIEXEC) + " -np 2 --oversubscribe " + SOFTIMPACT_BIN +
                     args + d + "/ranks");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("ensemble of 2 bags on 2 ranks"), std::string::npos) << r.output;
  // The serial call with checkpoints, killed (SIGKILL) whenever one of its runs reaches step
  // 6000 and resumed until it ends: a run that saved at 6000 resumes past it, so each of the
  // four is killed there at most once. The same bytes still.
  const std::string serial = d + "/serial";
  const std::string killed = "SOFTIMPACT_TEST_KILL_AT_STEP=6000 " + std::string(SOFTIMPACT_BIN);
  r = run_shell(killed + args + serial + " --checkpoint-every 2000");
  ASSERT_NE(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("compacting"), std::string::npos) << r.output; // the ranks' cubes
  int kills = 1;
  for (; kills < 6; ++kills) {
    ASSERT_TRUE(fs::exists(serial + ".checkpoint/command"));
    r = run_shell(killed + " paper --resume " + serial);
    if (r.code == 0)
      break;
  }
  ASSERT_EQ(r.code, 0) << r.output;
  // Seed 6's runs start once seed 5's study is whole, so at least one kill falls in each.
  EXPECT_GE(kills, 2) << "the runs were killed fewer than twice in all";
  EXPECT_FALSE(fs::exists(serial + ".checkpoint"));
  for (const char* f : {"seed5/summary.csv", "seed6/summary.csv"})
    EXPECT_EQ(lines_without(d + "/ranks/" + f, {"wall_seconds"}),
              lines_without(serial + "/" + f, {"wall_seconds"}))
        << f;
  for (const char* f : {"ensemble.csv", "ensemble.md", "seed5/test4_force.csv",
                        "seed6/test7_force.csv", "seed6/test4_rings.csv"}) {
    EXPECT_FALSE(bytes_of(d + "/ranks/" + f).empty()) << f;
    EXPECT_EQ(bytes_of(d + "/serial/" + f), bytes_of(d + "/ranks/" + f)) << f;
  }
  // A call into the same folder stopped (SIGTERM) in its first seed's study: the ensemble's
  // folder is not staged, so it keeps each seed's study whole and loses the earlier ensemble
  // files, and the message says so rather than "keeps its previous result".
  const std::string ranks = d + "/ranks";
  r = run_shell(std::string(SOFTIMPACT_BIN) + args + ranks + " > " + d +
                "/term.log 2>&1 & pid=$!; for i in $(seq 300); do ls -d " + ranks +
                "/seed*.partial-* > /dev/null 2>&1 && break; sleep 0.1; done; sleep 0.3; "
                "kill -TERM $pid; wait $pid; echo \"exit $?\"; cat " +
                d + "/term.log");
  EXPECT_NE(r.output.find("exit 143"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(ranks + " keeps each seed's study whole"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("keeps its previous result"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(ranks + "/ensemble.md"));
  for (const char* f : {"seed5/summary.csv", "seed6/summary.csv"})
    EXPECT_EQ(lines_without(ranks + "/" + f, {"wall_seconds"}),
              lines_without(serial + "/" + f, {"wall_seconds"}))
        << f;
  for (const auto& e : fs::directory_iterator(ranks))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
}
#endif

TEST(Cli, BagWiderThanThePlatesWindowOrOffItIsRefusedBeforeAnyOutput) {
  NEEDS_THE_PLATE();
  // The R = 4 mm bag on a coupon whose clamped window is 8 x 5 mm: it would land on the clamp.
  const std::string d = temp_dir("wide_bag");
  const std::string plate =
      write(d + "/plate.prm", "subsection Geometry\n  set Length x = 0.012\n  set Length y = "
                              "0.009\nend\nsubsection Support\n  set Window x = 0.008\n  set "
                              "Window y = 0.005\nend\n");
  for (const char* type : {"plate", "modal plate", "auto"}) {
    const auto r = softimpact(
        "run " +
        write(d + "/s.prm", target_scene(d, std::string("  set Type = ") + type +
                                                "\n  set Plate file = " + plate + "\n")) +
        " --out " + d + "/out");
    EXPECT_EQ(r.code, 2) << type << ": " << r.output;
    EXPECT_NE(r.output.find("Impactor/Radius = 4"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("up to 2.5 mm"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d + "/out")) << type;
  }
  // On a 30 x 20 mm window: an impact point off it, and one the 4 mm bag overhangs, whether
  // run alone or by coupled (which refuses the scene for all its targets at once).
  const std::string wide =
      write(d + "/wide.prm", "subsection Geometry\n  set Length x = 0.04\n  set Length y = "
                             "0.03\nend\nsubsection Support\n  set Window x = 0.03\n  set "
                             "Window y = 0.02\nend\n");
  const std::pair<const char*, const char*> bad[] = {
      {"  set Impact point x = 0.02\n",
       "Target/Impact point x = 0.02 (20 mm) is off the plate's free span, 30 x 20 mm"},
      {"  set Impact point y = -0.007\n",
       "Target/Impact point y = -0.007 (-7 mm) with Impactor/Radius = 4 (4 mm): the bag reaches "
       "past the edge of the plate's free span, 30 x 20 mm"}};
  for (const auto& [entry, message] : bad)
    for (const char* type : {"plate", "modal plate", "spring mass", "auto"}) {
      const std::string scene =
          write(d + "/off.prm", target_scene(d, std::string("  set Type = ") + type +
                                                    "\n  set Plate file = " + wide + "\n" + entry));
      const auto r = softimpact("run " + scene + " --out " + d + "/out");
      EXPECT_EQ(r.code, 2) << type << ": " << r.output;
      EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
      EXPECT_NE(r.output.find("allowed: |Target/Impact point"), std::string::npos) << r.output;
      EXPECT_FALSE(fs::exists(d + "/out")) << type;
    }
  const auto r = softimpact("coupled --scene " + d + "/off.prm --out " + d + "/coupled");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("Target/Impact point y = -0.007"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/coupled"));
}

TEST(Cli, PlateStepPastTheExplicitLimitNamesTheRateBeforeAnyOutput) {
  NEEDS_THE_PLATE();
  // An explicit plate (forced by its file) stepped every 3 DEM steps of 0.1 us: past its
  // critical step, which the scene's rate and time step make.
  const std::string d = temp_dir("plate_step");
  const std::string plate =
      coarse_plate(d, "plate", "subsection Transient\n  set Method = explicit\nend\n");
  const auto r =
      softimpact("run " +
                 write(d + "/s.prm", target_scene(d, "  set Type = plate\n  set Coupling rate = 3\n"
                                                     "  set Plate file = " +
                                                         plate + "\n")) +
                 " --out " + d + "/out");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("Target/Coupling rate = 3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("allowed: a coupling rate up to"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/out"));
}

// Reliability, second pass (issue 31): what used to end with exit 0 or take the user's files.

TEST(Cli, FoldersBesideTheOutputAreTheUsersAndStay) {
  // Only a stage that a softimpact process made and recorded (its pid in .softimpact-stage),
  // and that process dead, is cleaned up; folders that merely look like one stay, and so do
  // the user's files in the checkpoint folder.
  const std::string d = temp_dir("beside");
  const std::string scene = write(d + "/s.prm", small_scene(d, "  set Snapshots = false\n"));
  const std::string out = d + "/out";
  for (const std::string& f :
       {out + ".partial-999999999", out + ".old-2023", out + ".checkpoint/notes"}) {
    fs::create_directories(f);
    write(f + "/user.txt", "the user's\n");
  }
  fs::create_directories(out + ".partial-999999998");
  write(out + ".partial-999999998/.softimpact-stage", "999999998\n"); // a killed run's stage
  const auto r = softimpact("run " + scene + " --out " + out + " --checkpoint-every 1000");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out + "/summary.csv"));
  for (const std::string& f :
       {out + ".partial-999999999", out + ".old-2023", out + ".checkpoint/notes"})
    EXPECT_EQ(bytes_of(f + "/user.txt"), "the user's\n") << f;
  EXPECT_FALSE(fs::exists(out + ".partial-999999998")) << "a dead command's own stage goes";
  EXPECT_FALSE(fs::exists(out + ".checkpoint/command")) << "the finished run's checkpoint goes";
  EXPECT_NE(r.output.find("kept " + out + ".checkpoint"), std::string::npos) << r.output;
}

TEST(Cli, ScalesThatAreNotFiniteAreRefusedBeforeAnyOutput) {
  // Every entry in its range, yet T_c = sqrt(M / K) underflows to 0 and the speeds overflow.
  const std::string d = temp_dir("scales");
  const std::string scene =
      write(d + "/s.prm", small_scene(d) + "subsection Units\n  set Length = 0.001\n  set Mass = "
                                           "4.9e-324\n  set Stiffness = 10471975.511966\nend\n");
  const auto r = softimpact("run " + scene + " --out " + d + "/out");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("Units/Length = 0.001, Mass = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("finite and > 0"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/out"));
}

TEST(Cli, PlateResultsThatAreNotFiniteAreErrors) {
  NEEDS_THE_PLATE();
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  const std::string d = temp_dir("plate_finite");
  // A load too large for doubles: the static solution's energy is not a number (exit 3, no
  // file).
  auto r = softimpact("plate " + write(d + "/huge.prm", "subsection Static load\n  set Magnitude = "
                                                        "1e308\nend\nsubsection Run\n  set "
                                                        "Output directory = " +
                                                            d + "/huge\nend\n"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("not a finite number"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/huge/static.csv"));
  // Plates too thin for their cells (in-plane size over layer thickness past 1e4: a stiffness
  // with no digits left, which gave NaN at 1e-300 m and modes of 0 Hz at 1e-9 m) are refused
  // by name before any work (exit 2).
  for (const std::string thickness : {"1e-300", "1e-9"}) {
    r = softimpact("plate " +
                   write(d + "/thin.prm", "subsection Geometry\n  set Thickness = " + thickness +
                                              "\nend\nsubsection Run\n  set "
                                              "Analysis = modal\n  set Output directory = " +
                                              d + "/thin\nend\n"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("Geometry/Thickness (over its element layers, against Mesh/Cells x "
                            "and y)"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(d + "/thin"));
  }
  // A mass too small for the eigensolver: its failure in one line, not PETSc's error numbers
  // and call trace.
  r = softimpact("plate " + write(d + "/light.prm", "subsection Material\n  set Ply density = "
                                                    "1e-300\nend\nsubsection Run\n  set Analysis "
                                                    "= modal\n  set Output directory = " +
                                                        d + "/light\nend\n"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("the modal solver (SLEPc's Krylov-Schur"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("PETSC ERROR"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/light/modes.csv"));
  // More modes than the mesh has (SLEPc's "(none)"): the entry and what the mesh allows.
  r = softimpact("plate " + write(d + "/few.prm", "subsection Mesh\n  set Cells x = 1\n  set Cells "
                                                  "y = 1\n  set Element layers = 1\nend\n"
                                                  "subsection Modal\n  set Number of modes = 500\n"
                                                  "end\nsubsection Run\n  set Analysis = modal\n"
                                                  "  set Output directory = " +
                                                      d + "/few\nend\n"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("Modal/Number of modes = 500 is more than this mesh has"),
            std::string::npos)
      << r.output;
  // Moduli no material has (1e-300 Pa: no critical step, or a static deflection of 1e304 m
  // with exit 0; E22 = 1e-300 refused as another entry's fault) are refused by name with the
  // range of materials, 1e3 to 1e13 Pa, before any work (exit 2).
  for (const auto& [lines, entry] :
       {std::pair<std::string, std::string>{"  set Type = isotropic\n", "Young modulus"},
        {"", "E22"}}) {
    r = softimpact("plate " +
                   write(d + "/soft.prm", "subsection Material\n" + lines + "  set " + entry +
                                              " = 1e-300\nend\nsubsection Run\n  set "
                                              "Analysis = transient\n  set Output "
                                              "directory = " +
                                              d + "/soft\nend\n"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("entry named " + entry), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("[Double 1000...1e+13"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d + "/soft"));
  }
}

TEST(Cli, SighupAndSigquitStopARunAsSigtermDoes) {
  // The terminal closing (SIGHUP) or SIGQUIT saves the run's state and removes its stage.
  const std::string d = temp_dir("hangup");
  const std::string slow = write(d + "/slow.prm", small_scene(d, "  set Impact speed = 0.00001\n"
                                                                 "  set Max steps = 400000\n"
                                                                 "  set Stop time after release = "
                                                                 "1000000\n"
                                                                 "  set Snapshots = false\n"));
  for (const auto& [signal, code] :
       {std::pair<std::string, std::string>{"HUP", "129"}, {"QUIT", "131"}}) {
    const std::string out = d + "/out" + signal;
    const auto r = run_shell(std::string(SOFTIMPACT_BIN) + " run " + slow + " --out " + out +
                             " --checkpoint-every 1000 > " + d +
                             "/log 2>&1 & pid=$!; for i in "
                             "$(seq 2400); do test -f " +
                             out + ".checkpoint/run.state && break; sleep 0.05; done; kill -" +
                             signal + " $pid; wait $pid; echo \"exit $?\"; cat " + d + "/log");
    EXPECT_NE(r.output.find("exit " + code), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("stopped by SIG" + signal), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("softimpact run --resume " + out), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(out + ".checkpoint/run.state"));
    EXPECT_FALSE(fs::exists(out));
    for (const auto& e : fs::directory_iterator(d))
      EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
  }
}

TEST(Cli, AFailedWriteToStandardOutputIsAnError) {
  const auto r = run_shell("{ " + std::string(SOFTIMPACT_BIN) + " parameters > /dev/full; }");
  EXPECT_NE(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("cannot write to standard output"), std::string::npos) << r.output;
}

#if defined(SOFTIMPACT_MPIEXEC)
TEST(Cli, SeveralRanksWithoutAPlateAreRefusedBeforeAnyOutput) {
  // Every rank would write and commit the same folder (a rank's empty stage could replace rank
  // 0's full one): one rank only, said before any work.
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  const std::string d = temp_dir("ranks_rigid");
  const std::string scene = write(d + "/s.prm", small_scene(d));
  const std::string mpi =
      std::string(SOFTIMPACT_MPIEXEC) + " -np 2 --oversubscribe " + SOFTIMPACT_BIN;
  for (const std::string& command : {" run " + scene, " build " + scene}) {
    const auto r = run_shell(mpi + command + " --out " + d + "/out");
    EXPECT_EQ(r.code, 2) << command << ": " << r.output;
    EXPECT_NE(r.output.find("under mpirun on 2 ranks"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d + "/out")) << command;
    for (const auto& e : fs::directory_iterator(d))
      EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
  }
}
#endif

TEST(Cli, MessagesNameTheLinesOfIncludedFilesWithoutQuotingThem) {
  // A scene that includes a file it only names (another user's, a system file): a line of that
  // file that does not parse is named by its file and line, never printed; a file that errs
  // when read is refused, not read as empty.
  const std::string d = temp_dir("include_quote");
  write(d + "/secret.txt", "# the user's notes\npassword = hunter2\n");
  auto r =
      softimpact("run " + write(d + "/s.prm", small_scene(d) + "include " + d + "/secret.txt\n"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(r.output.find("hunter2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Line <2> of file <" + d + "/secret.txt>"), std::string::npos)
      << r.output;
  // The scene's own lines are still quoted.
  r = softimpact("run " + write(d + "/own.prm", small_scene(d) + "sett Radius = 4\n"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("<sett Radius = 4>"), std::string::npos) << r.output;
  r = softimpact("run " + write(d + "/mem.prm", "include /proc/self/mem\n"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/proc/self/mem' cannot be read"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/out"));
}

TEST(Cli, ACacheEntryThatIsNotAFileIsRemade) {
  // A FIFO in the cube's place used to hang every run, a link to /dev/zero to read until memory
  // ran out, a folder to fail every run: each is now reported, removed and compacted again, and
  // the run's results are those of the first run.
  const std::string d = temp_dir("cache_entries");
  const std::string prm = write(d + "/s.prm", small_scene(d, "  set Snapshots = false\n"));
  const std::string cube = cube_of_a_first_run(d, prm);
  Outcome r{};
  const std::string force = bytes_of(d + "/out/force.csv"), whole = bytes_of(cube);
  for (const std::string what : {"fifo", "link", "folder"}) {
    fs::remove_all(cube);
    if (what == "fifo")
      ASSERT_EQ(::mkfifo(cube.c_str(), 0600), 0);
    else if (what == "link")
      fs::create_symlink("/dev/zero", cube);
    else
      fs::create_directories(cube + "/inside");
    r = run_shell("timeout 120 " + std::string(SOFTIMPACT_BIN) + " run " + prm);
    ASSERT_EQ(r.code, 0) << what << ": " << r.output;
    EXPECT_NE(r.output.find("warning: the cache file " + cube), std::string::npos) << r.output;
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(cube))) << what;
    EXPECT_EQ(bytes_of(cube), whole) << what;
    EXPECT_EQ(bytes_of(d + "/out/force.csv"), force) << what;
  }
}

TEST(Cli, BadPlateFilesAreBadInput) {
  // Each refused with exit 2 and the entry named, as every other bad input (they used to exit 1,
  // or say only `stoul`).
  NEEDS_THE_PLATE();
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  const std::string d = temp_dir("bad_plates");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"subsection Material\n  set Layup = [45/0]_99999999999999999999\nend\n",
       "repeat count outside [1, 1000]"},
      {"subsection Material\n  set Layup = [0/90]_1000s\nend\n", "at most 250 groups"},
      {"subsection Run\n  set Analysis = transient\n  set Output directory = " + d +
           "/step\nend\nsubsection Transient\n  set Method = explicit\n  set Time step = "
           "1e-5\nend\n",
       "exceeds the estimated critical step"}};
  for (const auto& [text, says] : cases) {
    const auto r = softimpact("plate " + write(d + "/p.prm", text));
    EXPECT_EQ(r.code, 2) << text << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(d + "/step/transient.csv"));
}

TEST(Cli, OutputPathsThatCannotTakeAResultAreRefusedBeforeAnyWork) {
  // They used to pass the check and fail once the cube was compacted and the run done: a last
  // name too long for its stage's suffix, a path with no folder of its own, a dangling link.
  const std::string d = temp_dir("out_paths");
  const std::string scene = write(d + "/s.prm", small_scene(d));
  fs::create_directories(d + "/empty");
  fs::create_symlink(d + "/nowhere", d + "/dangling");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--out " + d + "/" + std::string(240, 'x'), "so that its stage's name fits"},
      {"--out .", "names no folder of its own"},
      {"--out " + d + "/dangling", "is a symbolic link"}};
  for (const auto& [out, says] : cases) {
    const auto r =
        run_shell("cd " + d + "/empty && " + SOFTIMPACT_BIN + " run " + scene + " " + out);
    EXPECT_EQ(r.code, 2) << out << ": " << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d + "/cache")) << "no work before the refusal: " << out;
  }
  EXPECT_TRUE(fs::is_empty(d + "/empty"));
}

// A plate run writes the damage at the end of each force window (damage.csv) and each mode's
// onset (onset.csv, docs/damage.md). Every criterion is a function of the stresses over the
// strengths, so the same run with every strength a thousandth as large (the same bits
// otherwise: the indices do not act back on the plate) has every load factor a thousandth, to
// round-off. Each onset is the first window whose load factor is at most 1, with that
// window's force (force.csv's, in newtons); a mode that never reaches it says how far it
// stayed. Both materials: the isotropic coupon's two modes, the laminate's seven.
namespace {
// A thousand times the weak plate's load factor over the strong one's: 1 also where both are
// infinite (no stress of the mode's kind anywhere, in either).
double thousand_times(double weak, double strong) {
  return std::isinf(weak) && std::isinf(strong) ? 1.0 : weak * 1000 / strong;
}

// onset.csv against damage.csv's columns: each mode's onset the first window at a load factor
// of at most 1 with its window's force, its smallest load factor the run's. Columns: mode,
// onset, window, t_s, F_N, x_m, y_m, z_m, ply, index, smallest_load_factor. Returns its rows.
std::size_t checked_onsets(const std::string& onset_text,
                           std::map<std::string, std::vector<double>>& damage) {
  const auto& windows = damage["window"];
  std::istringstream lines(onset_text);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "mode,onset,window,t_s,F_N,x_m,y_m,z_m,ply,index,smallest_load_factor");
  std::size_t row = 0;
  for (; std::getline(lines, line); ++row) {
    const std::vector<std::string> cell = csv_cells(line);
    EXPECT_EQ(cell.size(), 11u) << line;
    if (cell.size() != 11u)
      return row;
    const std::string& mode = cell[0];
    const auto& factor = damage[mode + "_load_factor"];
    EXPECT_EQ(factor.size(), windows.size()) << mode;
    std::size_t first = factor.size();
    double smallest = INFINITY;
    for (std::size_t k = 0; k < factor.size(); ++k) {
      smallest = std::min(smallest, factor[k]);
      if (factor[k] <= 1 && first == factor.size())
        first = k;
    }
    EXPECT_NEAR(std::stod(cell[10]), smallest, 1e-7 * smallest) << mode;
    EXPECT_EQ(cell[1] == "yes", first < factor.size()) << line;
    if (cell[1] == "yes" && first < windows.size()) {
      EXPECT_EQ(std::stod(cell[2]), windows[first]) << mode;
      EXPECT_NEAR(std::stod(cell[4]), damage["F_N"][first], 1e-9) << mode;
    }
  }
  return row;
}
} // namespace

TEST(Cli, APlateOrModalRunWritesItsDamageAndEveryLoadFactorScalesWithTheStrengths) {
  NEEDS_THE_PLATE();
  const std::string d = temp_dir("damage");
  const std::string isotropic = "subsection Material\n  set Type = isotropic\nend\n";
  const std::string mesh = "subsection Mesh\n  set Cells x = 6\n  set Cells y = 4\nend\n";
  const std::string weak_isotropic =
      "subsection Strength\n  set Yield strength = 503e3\n  set Tensile strength = 572e3\nend\n";
  const std::string weak_plies = "subsection Strength\n  set Xt = 2326.2e3\n  set Xc = 1200.1e3\n"
                                 "  set Yt = 62.3e3\n  set Yc = 199.8e3\n  set S12 = 92.3e3\n"
                                 "  set S23 = 75.3e3\n  set Zt = 62.3e3\n  set S13 = 92.3e3\nend\n";
  const double newton = 10471975.511966 * 0.001; // K_moy r_moy of target_scene's units
  // The full plate's stresses, and the laminate's on the modal rung (summed from its basis,
  // docs/damage.md; each plate text has its own reduction and basis in the cache).
  for (const std::string target : {"plate", "modal plate"})
    for (const bool laminate : {false, true}) {
      if (target != "plate" && !laminate)
        continue;
      SCOPED_TRACE(target + (laminate ? ", laminate" : ", isotropic"));
      std::map<std::string, std::vector<double>> damage[2];
      std::string onset_text[2];
      for (int weak = 0; weak < 2; ++weak) {
        const std::string name = std::string(target == "plate" ? "" : "modal_") +
                                 (laminate ? "l" : "i") + (weak ? "_weak" : "");
        const std::string plate = write(d + "/" + name + ".prm",
                                        (laminate ? "" : isotropic) + mesh +
                                            (weak ? (laminate ? weak_plies : weak_isotropic) : ""));
        const std::string scene = write(
            d + "/" + name + "_s.prm",
            target_scene(d, "  set Type = " + target + "\n  set Plate file = " + plate + "\n"));
        const std::string out = d + "/" + name;
        const auto r = softimpact("run " + scene + " --out " + out);
        ASSERT_EQ(r.code, 0) << r.output;
        EXPECT_NE(r.output.find("damage onset (onset.csv)"), std::string::npos) << r.output;
        EXPECT_EQ(r.output.find("the modal rung's stresses:") != std::string::npos,
                  target != "plate")
            << r.output;
        damage[weak] = csv_columns(out + "/damage.csv");
        onset_text[weak] = bytes_of(out + "/onset.csv");
        auto force = csv_columns(out + "/force.csv");
        const auto& windows = damage[weak]["window"];
        ASSERT_FALSE(windows.empty());
        for (std::size_t k = 0; k < windows.size(); ++k)
          EXPECT_NEAR(damage[weak]["F_N"][k],
                      force["F"][static_cast<std::size_t>(windows[k])] * newton,
                      1e-6 * std::abs(damage[weak]["F_N"][k]) + 1e-9);
        EXPECT_EQ(checked_onsets(onset_text[weak], damage[weak]), laminate ? 7u : 2u);
        // ParaView: each window's plies (and a laminate's interfaces) in impact.pvd; the last
        // frame's envelope of each mode is the largest index damage.csv had for it (for the
        // criteria of degree one or two alone: there the hotspot's index is the largest).
        const std::string pvd = bytes_of(out + "/impact.pvd");
        EXPECT_NE(pvd.find("vtk/damage_plies_0000.vtu"), std::string::npos) << pvd;
        EXPECT_EQ(pvd.find("vtk/damage_interfaces_0000.vtu") != std::string::npos, laminate) << pvd;
        char last[64];
        std::snprintf(last, sizeof last, "/vtk/damage_plies_%04zu.vtu", windows.size() - 1);
        const std::string vtu = bytes_of(out + last);
        for (const std::string mode : {laminate ? "fibre_tension" : "von_mises",
                                       laminate ? "matrix_tension" : "max_principal"}) {
          const std::size_t at = vtu.find("Name=\"" + mode + "_envelope\"");
          ASSERT_NE(at, std::string::npos) << mode;
          std::istringstream values(vtu.substr(vtu.find('>', at) + 1));
          double largest = 0;
          for (double v; values >> v;)
            largest = std::max(largest, v);
          const auto& index = damage[weak][mode + "_index"];
          EXPECT_NEAR(largest, *std::max_element(index.begin(), index.end()), 1e-7 * largest)
              << mode;
        }
      }
      // The weak plate: the same windows, every load factor a thousandth, and onset.
      ASSERT_EQ(damage[1]["window"], damage[0]["window"]);
      std::size_t factors = 0;
      for (const auto& [name, values] : damage[0]) {
        if (name.find("_load_factor") == std::string::npos)
          continue;
        ++factors;
        for (std::size_t k = 0; k < values.size(); ++k)
          EXPECT_NEAR(thousand_times(damage[1][name][k], values[k]), 1, 1e-9) << name << " " << k;
      }
      EXPECT_EQ(factors, laminate ? 7u : 2u);
      EXPECT_NE(onset_text[1].find(",yes,"), std::string::npos) << onset_text[1];
    }
}

namespace {

// A seed's trials.csv of `softimpact threshold`: each trial's speed, with its ledger error
// checked against its run's summary.csv; `drift` set when one is past 1 %.
std::vector<double> trial_speeds(const std::string& seed_dir, bool& drift) {
  std::vector<double> speeds;
  std::ifstream trials(seed_dir + "/trials.csv");
  std::string t;
  std::getline(trials, t);
  EXPECT_EQ(t, "seed,speed_m_s,onset,mode,t_onset_s,F_onset_N,peak_F_N,smallest_load_factor,"
               "ledger_error");
  while (std::getline(trials, t)) {
    const std::vector<std::string> cells = csv_cells(t);
    EXPECT_EQ(cells.size(), 9u) << t;
    if (cells.size() != 9u)
      continue;
    speeds.push_back(std::stod(cells[1]));
    char name[64];
    std::snprintf(name, sizeof name, "/v%.4f", speeds.back());
    const double ledger = std::stod(cells[8]);
    EXPECT_NEAR(ledger, csv_columns(seed_dir + name + "/summary.csv")["ledger_error"].at(0),
                1e-9 * ledger);
    drift = drift || ledger > 0.01;
  }
  return speeds;
}

} // namespace

// softimpact threshold (docs/damage.md): on each seed, bisection between --speeds to
// --resolution. Its trials are runs whose files say onset or not: the final bracket's low end
// has no onset of the modes asked, its high end has, the two within the resolution, the
// threshold their middle, the force at onset the high end's; as many trials as the halvings
// need plus the two ends. A range that does not bracket onset is said so, with no number; a
// mode the plate has not, reversed speeds and a target without ply stresses are refused.
TEST(Cli, TheThresholdSpeedIsBracketedByItsOwnTrials) {
  NEEDS_THE_PLATE();
  const std::string d = temp_dir("threshold");
  // The coarse aluminium coupon at a hundredth of its strengths: onset near 10 m/s here.
  const std::string plate = coarse_plate(d, "weak",
                                         "subsection Strength\n  set Yield strength = 5.03e6\n"
                                         "  set Tensile strength = 5.72e6\nend\n");
  const std::string scene = write(
      d + "/s.prm", target_scene(d, "  set Type = plate\n  set Plate file = " + plate + "\n"));
  const std::string out = d + "/out";
  auto r = softimpact("threshold --out " + out + " --scene " + scene +
                      " --speeds 4,40 --resolution 2 --seeds 2010,2011 --jobs 2");
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(out + "/threshold.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "seed,threshold_m_s,low_m_s,high_m_s,statement,mode,F_onset_N,peak_F_N,trials");
  int rows = 0;
  bool any_drift = false;
  const auto onset_of = [](const std::string& dir) {
    std::ifstream f(dir + "/onset.csv");
    std::string l;
    std::getline(f, l);
    bool any = false;
    while (std::getline(f, l))
      any = any || l.find(",yes,") != std::string::npos;
    return any;
  };
  for (; std::getline(in, line); ++rows) {
    const std::vector<std::string> c = csv_cells(line);
    ASSERT_EQ(c.size(), 9u) << line;
    ASSERT_EQ(c[4], "bracketed") << line;
    const double threshold = std::stod(c[1]), lo = std::stod(c[2]), hi = std::stod(c[3]);
    EXPECT_GT(hi, lo);
    EXPECT_LE(hi - lo, 2.0);
    EXPECT_NEAR(threshold, 0.5 * (lo + hi), 1e-9);
    EXPECT_EQ(std::stoi(c[8]), 2 + 5); // 36 m/s halved to at most 2: 5 times, and the two ends
    // The bracket's ends are trials: none at the low end, onset at the high end.
    const std::string seed_dir = out + "/seed" + c[0];
    char lo_name[64], hi_name[64];
    std::snprintf(lo_name, sizeof lo_name, "/v%.4f", lo);
    std::snprintf(hi_name, sizeof hi_name, "/v%.4f", hi);
    ASSERT_TRUE(fs::exists(seed_dir + lo_name + "/onset.csv")) << seed_dir << lo_name;
    EXPECT_FALSE(onset_of(seed_dir + lo_name)) << lo;
    EXPECT_TRUE(onset_of(seed_dir + hi_name)) << hi;
    // Every trial below the bracket has no onset, every one above has (onset grows with speed).
    const std::vector<double> speeds = trial_speeds(seed_dir, any_drift);
    ASSERT_EQ(speeds.size(), 7u);
    for (double v : speeds) {
      char name[64];
      std::snprintf(name, sizeof name, "/v%.4f", v);
      EXPECT_EQ(onset_of(seed_dir + name), v >= hi) << v;
    }
    // The force at onset: the high end's onset.csv (the earliest mode's).
    std::ifstream f(seed_dir + hi_name + "/onset.csv");
    std::string l;
    std::getline(f, l);
    double earliest_window = INFINITY, force = NAN;
    while (std::getline(f, l)) {
      const std::vector<std::string> o = csv_cells(l);
      if (o[1] == "yes" && std::stod(o[2]) < earliest_window) {
        earliest_window = std::stod(o[2]);
        force = std::stod(o[4]);
      }
    }
    EXPECT_NEAR(std::stod(c[6]), force, 1e-9 * force) << line;
  }
  EXPECT_EQ(rows, 2);
  EXPECT_TRUE(fs::exists(out + "/report.md"));
  EXPECT_EQ(bytes_of(out + "/report.md").find("**Warning:** the energy ledgers") !=
                std::string::npos,
            any_drift);

  // A range without onset: said, no number, exit 0.
  r = softimpact("threshold --out " + d + "/slow --scene " + scene + " --speeds 0.5,1");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string text = bytes_of(d + "/slow/threshold.csv");
  EXPECT_NE(text.find(",,1,,no onset up to 1 m/s"), std::string::npos) << text;
  EXPECT_NE(bytes_of(d + "/slow/report.md").find("no threshold"), std::string::npos);
}

TEST(Cli, ThresholdRefusesWhatCannotGiveOnsetBeforeAnyWork) {
  NEEDS_THE_PLATE();
  const std::string d = temp_dir("threshold_refusals");
  const std::string plate = coarse_plate(d, "weak", "");
  const std::string scene = write(
      d + "/s.prm", target_scene(d, "  set Type = plate\n  set Plate file = " + plate + "\n"));
  // Each a usage error naming the entry, and nothing written.
  const auto refused = [&](const std::string& options, const std::string& message) {
    const auto r = softimpact("threshold --out " + d + "/x " + options);
    EXPECT_EQ(r.code, 2) << options;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  };
  refused("--scene " + scene + " --mode delamination",
          "--mode delamination: not a mode of an isotropic plate (allowed: any, von_mises, "
          "max_principal)");
  refused("--scene " + scene + " --speeds 40,4", "--speeds 40,4: needs 0 < LO < HI");
  const std::string rigid = write(d + "/rigid.prm", target_scene(d, "  set Type = rigid plane\n"));
  refused("--scene " + rigid, "Target/Type = rigid plane has no ply stresses");
  refused("--scene " + scene + " --target 'spring mass'",
          "--target 'spring mass' has no ply stresses (allowed: plate, modal plate, or auto");
  refused("--scene " + scene + " --target rubber", "--target 'rubber' is not one of");
  EXPECT_FALSE(fs::exists(d + "/x"));
}

namespace {

// A csv file's rows as column -> text.
std::vector<std::map<std::string, std::string>> csv_rows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> names = csv_cells(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> c = csv_cells(line);
    EXPECT_EQ(c.size(), names.size()) << path << ": " << line;
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < c.size() && k < names.size(); ++k)
      row[names[k]] = c[k];
    rows.push_back(row);
  }
  return rows;
}

} // namespace

// softimpact convergence (docs/convergence.md): the full plate on each mesh and seed, its
// figures those of the run's own files (the peak force in N from summary.csv's in units of
// Stiffness x Length); each mesh's mean the mean over the seeds; the converged peak either
// Richardson's value, whose order p solves (h1^p - h2^p) / (h2^p - h3^p) = (f1 - f2) / (f2 - f3)
// with h the cube root of the cell count's inverse, or the finest mesh's; the unknowns growing
// with the mesh; the rigid plane without a deflection; a second study reuses the first's runs
// and runs only the mesh it adds. Bad meshes and a scene without a plate are refused by name
// before any work.
TEST(Cli, TheMeshConvergenceStudyReadsItsRunsAndExtrapolatesTheirMeans) {
  NEEDS_THE_PLATE();
  const std::string d = temp_dir("convergence");
  const std::string plate = coarse_plate(d);
  const std::string scene = write(
      d + "/s.prm", target_scene(d, "  set Type = plate\n  set Plate file = " + plate + "\n"));
  const std::string out = d + "/out";
  auto r = softimpact("convergence --out " + out + " --scene " + scene +
                      " --meshes 6x4x1,9x6x2,12x8x2 --seeds 2010,2011 --jobs 2");
  ASSERT_EQ(r.code, 0) << r.output;
  const double newton = 10471975.511966 * 0.001; // the scene's force unit [N]
  std::map<std::string, std::vector<double>> peaks;
  std::vector<std::string> order;
  std::map<std::string, double> unknowns;
  std::set<std::string> rungs;
  for (const auto& row : csv_rows(out + "/runs.csv")) {
    const std::string dir = row.at("target") == "plate"
                                ? out + "/mesh_" + row.at("mesh") + "/seed" + row.at("seed")
                                : out + "/rungs/" + row.at("target") + "/seed" + row.at("seed");
    const std::string folder = row.at("target") == "plate" ? dir : [&] {
      std::string f = dir;
      std::replace(f.begin(), f.end(), ' ', '_');
      return f;
    }();
    const double peak = csv_columns(folder + "/summary.csv")["peak_force"].at(0) * newton;
    EXPECT_NEAR(std::stod(row.at("peak_N")), peak, 1e-8 * peak) << folder;
    EXPECT_LT(std::stod(row.at("ledger_error")), 0.1) << folder;
    if (row.at("target") != "plate") {
      rungs.insert(row.at("target"));
      continue;
    }
    if (peaks.find(row.at("mesh")) == peaks.end())
      order.push_back(row.at("mesh"));
    peaks[row.at("mesh")].push_back(peak);
    unknowns[row.at("mesh")] = std::stod(row.at("unknowns"));
  }
  ASSERT_EQ(order, (std::vector<std::string>{"6x4x1", "9x6x2", "12x8x2"}));
  EXPECT_EQ(rungs, (std::set<std::string>{"rigid plane", "spring mass", "modal plate"}));
  EXPECT_LT(unknowns["6x4x1"], unknowns["9x6x2"]);
  EXPECT_LT(unknowns["9x6x2"], unknowns["12x8x2"]);
  EXPECT_NE(bytes_of(out + "/mesh_9x6x2/plate.prm").find("set Cells x = 9"), std::string::npos);
  std::vector<double> f;
  for (const std::string& m : order) {
    ASSERT_EQ(peaks[m].size(), 2u) << m;
    f.push_back(0.5 * (peaks[m][0] + peaks[m][1]));
  }
  for (const auto& row : csv_rows(out + "/meshes.csv"))
    if (row.at("measure") == "peak force") {
      const std::size_t i = std::find(order.begin(), order.end(), row.at("mesh")) - order.begin();
      ASSERT_LT(i, f.size()) << row.at("mesh");
      EXPECT_NEAR(std::stod(row.at("mean")), f[i], 1e-8 * f[i]);
    }
  bool found = false;
  for (const auto& row : csv_rows(out + "/converged.csv")) {
    if (row.at("measure") != "peak force")
      continue;
    found = true;
    const double value = std::stod(row.at("value")), p = std::stod(row.at("order"));
    if (row.at("how").rfind("Richardson", 0) != 0) {
      EXPECT_NEAR(value, f[2], 1e-8 * f[2]) << row.at("how");
      continue;
    }
    const double h1 = 1, h2 = std::cbrt(24.0 / (9 * 6 * 2)), h3 = std::cbrt(24.0 / (12 * 8 * 2));
    const auto hp = [&](double h) { return std::pow(h, p); };
    EXPECT_NEAR((hp(h1) - hp(h2)) / (hp(h2) - hp(h3)), (f[0] - f[1]) / (f[1] - f[2]), 1e-6);
    EXPECT_NEAR(value, f[2] - (f[1] - f[2]) * hp(h3) / (hp(h2) - hp(h3)), 1e-8 * f[2]);
  }
  EXPECT_TRUE(found);
  for (const auto& row : csv_rows(out + "/rungs.csv"))
    EXPECT_FALSE(row.at("rung") == "rigid plane" && row.at("measure") == "largest deflection");
  EXPECT_NE(bytes_of(out + "/report.md").find("The scene's own mesh (6x4x1)"), std::string::npos);

  // Again with a graded mesh beside the sequence, the rest taken from the first study: its 12
  // runs copied (their files the same bits), the graded one's 2 run, and judged.
  r = softimpact("convergence --out " + d + "/again --scene " + scene +
                 " --meshes 6x4x1,9x6x2,12x8x2 --also 8x6x2g2 --reuse " + out +
                 " --seeds 2010,2011 --jobs 2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(bytes_of(d + "/again/report.md").find("12 of the 14 runs copied from"),
            std::string::npos)
      << bytes_of(d + "/again/report.md");
  EXPECT_EQ(bytes_of(d + "/again/mesh_9x6x2/seed2011/force.csv"),
            bytes_of(out + "/mesh_9x6x2/seed2011/force.csv"));
  EXPECT_FALSE(fs::exists(d + "/again/mesh_8x6x2g2/seed2010/reused_from.txt"));
  bool graded = false;
  for (const auto& row : csv_rows(d + "/again/meshes.csv"))
    graded = graded || (row.at("mesh") == "8x6x2g2" && row.at("in_sequence") == "no");
  EXPECT_TRUE(graded);
  EXPECT_NE(bytes_of(d + "/again/mesh_8x6x2g2/plate.prm").find("set Grading = 2"),
            std::string::npos);
}

// convergence refuses before any work, by name: a mesh that does not read, a sequence that
// coarsens, a single mesh, a mesh the plate refuses (cells too flat), one that cannot fit the
// machine, a scene without a plate.
TEST(Cli, TheMeshConvergenceStudyRefusesBadMeshesByName) {
  NEEDS_THE_PLATE();
  const std::string d = temp_dir("convergence_refused");
  const std::string plate = coarse_plate(d);
  const std::string scene = write(
      d + "/s.prm", target_scene(d, "  set Type = plate\n  set Plate file = " + plate + "\n"));
  const auto refused = [&](const std::string& args, const std::string& message) {
    const auto x = softimpact("convergence --out " + d + "/x --scene " + args);
    EXPECT_EQ(x.code, 2) << args;
    EXPECT_NE(x.output.find(message), std::string::npos) << x.output;
    EXPECT_FALSE(fs::exists(d + "/x")) << args;
  };
  refused(scene + " --meshes 6x4,9x6x2", "--meshes 6x4,9x6x2: '6x4' is not a mesh");
  refused(scene + " --meshes 9x6x2,6x4x1", "--meshes: 6x4x1 after 9x6x2");
  refused(scene + " --meshes 9x6x2", "--meshes: 1 mesh(es) (allowed: two at least");
  const std::string thin =
      write(d + "/thin_scene.prm",
            target_scene(d, "  set Type = plate\n  set Plate file = " +
                                coarse_plate(d, "thin",
                                             "subsection Geometry\n  set Thickness = 2e-5\nend\n") +
                                "\n"));
  refused(thin + " --meshes 6x4x1,6x4x50", "--meshes' 6x4x50: Parameter 'Geometry/Thickness");
  refused(scene + " --meshes 6x4x1,400x400x50", "the largest share is --meshes' 400x400x50");
  const std::string rigid = write(d + "/rigid.prm", target_scene(d, "  set Type = rigid plane\n"));
  refused(rigid, "Target/Type = rigid plane has no mesh");
}
