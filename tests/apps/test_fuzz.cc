// A seeded, bounded fuzzer of the scene file and the files it names (docs/reliability.md):
// hundreds of mutated scenes on a tiny bag, each run as a user would run it. Every outcome must
// be a finished run (exit 0, finite results) or a clean refusal (exit 2, or 3 for a run that
// diverged) with a one-line message; never a signal, a hang, a library banner, a command run
// from a value, or a file left behind by a failed run.
//
// SOFTIMPACT_FUZZ_SEED and SOFTIMPACT_FUZZ_CASES replay or extend a campaign.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int code = -1;  // exit code, or -1
  int signal = 0; // the signal that ended it, or 0
  bool hung = false;
  std::string output;
};

// argv run in `cwd`, output to a file, killed after `limit` seconds.
Outcome run_child(const std::vector<std::string>& args, const std::string& cwd, double limit) {
  const std::string log = cwd + ".child.log"; // beside the box: one per box
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(cwd.c_str()) != 0)
      ::_exit(127);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<char*> argv;
    for (const std::string& a : args)
      argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  Outcome o;
  int status = 0;
  const auto start = std::chrono::steady_clock::now();
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > limit) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      o.hung = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status))
    o.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status) && !o.hung)
    o.signal = WTERMSIG(status);
  std::ifstream in(log, std::ios::binary);
  o.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return o;
}

// Everything under dir, but the cube cache (a failed run may leave a valid cube there).
std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
       ++it) {
    const std::string rel = fs::relative(it->path(), dir).string();
    if (rel.rfind("cache", 0) == 0) {
      it.disable_recursion_pending();
      continue;
    }
    out.insert(rel);
  }
  return out;
}

// The tiny scene: a bag of radius 2 (about 27 grains) from a 6^3 cube, no frames.
const std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>>
    base_scene = {
        {"Impactor", {{"Radius", "2"}, {"Seed", "7"}, {"Radius spread", "0.1"}}},
        {"Compaction", {{"Grains per side", "6"}, {"Cache directory", "cache"}}},
        {"Contact", {{"Damping ratio", "0.01"}, {"Stiffness", "1"}}},
        {"Load map", {{"Rings", "0"}, {"Cell size", "2"}}},
        {"Run",
         {{"Output directory", "out"},
          {"Snapshots", "false"},
          {"Time step", "0.1"},
          {"Impact speed", "0.02"},
          {"Stop time after release", "100"}}},
        {"Target", {{"Type", "rigid plane"}}},
};

// An entry a mutation may set, with its pattern as `softimpact parameters` prints it
// ("[Double 0...0.99 (inclusive)]"), so that half the values fall inside its range and reach
// the run, not just the parser.
struct Entry {
  std::string section, key, pattern, value;
};

std::string trimmed(const std::string& t) {
  const std::size_t a = t.find_first_not_of(' '), b = t.find_last_not_of(' ');
  return a == std::string::npos ? "" : t.substr(a, b - a + 1);
}

std::vector<Entry> listed_entries(const std::string& listing) {
  std::vector<Entry> out;
  std::istringstream in(listing);
  std::string line, section, pattern;
  while (std::getline(in, line)) {
    const std::size_t a = line.find_first_not_of(' ');
    if (a == std::string::npos)
      continue;
    if (line.compare(a, 11, "subsection ") == 0)
      section = line.substr(a + 11);
    else if (line.compare(a, 11, "# allowed: ") == 0)
      pattern = line.substr(a + 11);
    else if (line.compare(a, 4, "set ") == 0 && line.find(" = ") != std::string::npos) {
      const std::size_t eq = line.find(" = ");
      out.push_back({section, trimmed(line.substr(a + 4, eq - a - 4)), pattern,
                     trimmed(line.substr(eq + 3))});
      pattern.clear();
    }
  }
  return out;
}

const std::vector<std::string> values = {
    "0",
    "1",
    "-1",
    "2",
    "0.5",
    "3",
    "7",
    "10",
    "100",
    "1e3",
    "1e6",
    "1e9",
    "2147483647",
    "2147483648",
    "99999999999999999999",
    "1e308",
    "-1e308",
    "1e-300",
    "nan",
    "inf",
    "-inf",
    "",
    "abc",
    "1,2",
    "0x10",
    "1e",
    "true",
    "false",
    "yes",
    "0.0001",
    "0.99",
    "0.999999",
    "rigid plane",
    "spring mass",
    "modal plate",
    "plate",
    "auto",
    "out2",
    "sub/dir",
    "o'; touch pwned; '",
    "$(touch pwned)",
    "`touch pwned`",
    "a\\",
    "cache",
    "bag/particles.csv",
    "bag/joints.csv",
    "bad.csv",
    "plate.prm",
    "badplate.prm",
    "missing",
    "/dev/zero",
    ".",
    "scene.prm",
    std::string(3000, 'x'),
    "\xff\xfe",
    "1 # comment",
};

// A scene or plate file as sections of entries.
using Sections = std::map<std::string, std::map<std::string, std::string>>;

Sections tiny_scene() {
  Sections s;
  for (const auto& [section, set] : base_scene)
    for (const auto& [k, v] : set)
      s[section][k] = v;
  return s;
}

std::string prm_text(const Sections& scene) {
  std::ostringstream o;
  for (const auto& [section, set] : scene) {
    o << "subsection " << section << "\n";
    for (const auto& [k, v] : set)
      o << "  set " << k << " = " << v << "\n";
    o << "end\n";
  }
  return o.str();
}

struct Fuzzer {
  std::mt19937_64 rng;
  explicit Fuzzer(std::uint64_t seed) : rng(seed) {}
  std::size_t below(std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  }
  const std::string& any(const std::vector<std::string>& v) { return v[below(v.size())]; }

  // Half the time a value inside the entry's pattern (log-uniform over its range, capped at
  // 1e6) or, without a pattern, its default scaled by up to 100 either way; else one of the
  // hostile values.
  std::string value(const Entry& e) {
    char* end = nullptr;
    const double x0 = std::strtod(e.value.c_str(), &end);
    if (e.pattern.empty() && !e.value.empty() && *end == '\0' && below(2) == 0) {
      std::ostringstream o;
      o << x0 * std::pow(10.0, std::uniform_real_distribution<double>(-2, 2)(rng));
      return o.str();
    }
    double lo = 0, hi = 0;
    const bool whole = e.pattern.rfind("[Integer range ", 0) == 0;
    const bool real = e.pattern.rfind("[Double ", 0) == 0;
    if (below(2) == 0 && (whole || real)) {
      std::istringstream range(e.pattern.substr(whole ? 15 : 8));
      std::string l, h;
      std::getline(range, l, '.');
      range.ignore(2);
      range >> h;
      lo = std::atof(l.c_str());
      hi = h.rfind("MAX", 0) == 0 ? 1e6 : std::min(1e6, std::atof(h.c_str()));
      const double x =
          lo <= 0
              ? std::uniform_real_distribution<double>(0, 1)(rng) * std::min(hi, 10.0)
              : std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
      std::ostringstream o;
      if (whole)
        o << static_cast<long>(std::llround(x));
      else
        o << x;
      return o.str();
    }
    if (below(2) == 0 && e.pattern.rfind("[Selection ", 0) == 0) {
      std::vector<std::string> choices;
      std::istringstream in(e.pattern.substr(11, e.pattern.size() - 13));
      for (std::string c; std::getline(in, c, '|');)
        choices.push_back(c);
      return any(choices);
    }
    return any(values);
  }

  std::string json_text(const Sections& scene) {
    std::ostringstream o;
    o << "{";
    bool first_section = true;
    for (const auto& [section, set] : scene) {
      o << (first_section ? "" : ",") << "\n \"" << section << "\": {";
      bool first = true;
      for (const auto& [k, v] : set) {
        o << (first ? "" : ", ") << "\"" << k << "\": ";
        if (below(5) == 0)
          o << v; // a bare value: a number, or broken JSON
        else
          o << "\"" << v << "\"";
        first = false;
      }
      o << "}";
      first_section = false;
    }
    o << "\n}\n";
    return o.str();
  }

  // Damage to the text itself: a cut, a flipped byte, a dropped or repeated line, a stray
  // line, deep nesting, an include.
  void damage(std::string& t, bool json) {
    switch (below(9)) {
    case 0:
      t.resize(below(t.size() + 1));
      break;
    case 1:
      if (!t.empty())
        t[below(t.size())] = static_cast<char>(below(256));
      break;
    case 2: {
      const std::size_t a = t.find('\n', below(t.size()));
      if (a != std::string::npos)
        t.erase(a, t.find('\n', a + 1) - a);
      break;
    }
    case 3: {
      const std::size_t a = t.rfind('\n', below(t.size()));
      const std::size_t b = t.find('\n', a + 1);
      if (a != std::string::npos && b != std::string::npos)
        t.insert(b, t.substr(a, b - a));
      break;
    }
    case 4:
      t.insert(t.rfind('\n', below(t.size())) + 1,
               any({"end\n", "subsection Run\n", "set Time step\n", "set = 3\n",
                    "subsection Run\n  subsection Deeper\n  end\nend\n"}));
      break;
    case 5:
      if (json)
        t = std::string(200, '[') + t;
      else
        t = "include " + any({"scene.prm", "missing.prm", "/dev/zero", "other.prm", "."}) + "\n" +
            t;
      break;
    case 6:
      t.insert(below(t.size() + 1), std::string(1, '\0'));
      break;
    case 7:
      t += json ? "{" : "subsection Run\n";
      break;
    default:
      for (char& c : t)
        if (c == '\n' && below(8) == 0)
          c = ' ';
    }
  }
};

// Data files the scene may name: the tiny bag (built by softimpact itself, which also fills
// the cube cache), a damaged copy, and a plate, whole and damaged.
void write_data_files(const std::string& d) {
  std::ofstream(d + "/tiny.prm") << prm_text(tiny_scene());
  const Outcome built = run_child({SOFTIMPACT_BIN, "build", "tiny.prm", "--out", "bag"}, d, 120);
  ASSERT_EQ(built.code, 0) << built.output;
  fs::remove(d + "/tiny.prm");
  std::ifstream in(d + "/bag/particles.csv");
  std::string bad((std::istreambuf_iterator<char>(in)), {});
  bad.resize(bad.size() * 2 / 3); // a cut bag: a last line broken off
  bad += ",nan,-1\n";
  std::ofstream(d + "/bad.csv") << bad;
  std::ofstream(d + "/plate.prm") << "subsection Material\n  set Type = isotropic\nend\n"
                                     "subsection Mesh\n  set Cells x = 2\n  set Cells y = 2\nend\n";
  std::ofstream(d + "/badplate.prm") << "subsection Mesh\n  set Cells x = -3\nend\ninclude "
                                        "badplate.prm\n";
  std::ofstream(d + "/other.prm") << "include scene.prm\n";
}

// One mutated scene (and plate file, if any), drawn before any runs so that a seed gives the
// same scenes however many run at once.
struct Case {
  int index;
  std::string name, text, plate_text;
};

std::vector<Case> draw_cases(std::uint64_t seed, int cases, const std::vector<Entry>& entries,
                             const std::vector<Entry>& plate_entries) {
  Fuzzer fz(seed);
  std::vector<Case> out;
  for (int c = 0; c < cases; ++c) {
    Sections scene = tiny_scene();
    const std::size_t changes = 1 + fz.below(2);
    for (std::size_t k = 0; k < changes; ++k) {
      const Entry& e = entries[fz.below(entries.size())];
      scene[e.section][e.key] = fz.value(e);
    }
    // One scene in five on a plate whose own file is mutated: a coarse aluminium coupon.
    std::string plate_text;
    if (!plate_entries.empty() && fz.below(5) == 0) {
      scene["Units"] = {
          {"Length", "0.001"}, {"Mass", "1.0471975511966e-05"}, {"Stiffness", "10471975.511966"}};
      scene["Target"]["Type"] = fz.any({"spring mass", "modal plate", "plate", "auto"});
      scene["Target"]["Plate file"] = "fuzzplate.prm";
      Sections plate = {{"Material", {{"Type", "isotropic"}}},
                        {"Mesh", {{"Cells x", "2"}, {"Cells y", "2"}}}};
      const std::size_t plate_changes = 1 + fz.below(2);
      for (std::size_t k = 0; k < plate_changes; ++k) {
        const Entry& e = plate_entries[fz.below(plate_entries.size())];
        plate[e.section][e.key] = fz.value(e);
      }
      plate_text = prm_text(plate);
      if (fz.below(4) == 0)
        fz.damage(plate_text, false);
    }
    const bool json = fz.below(5) == 0;
    std::string text = json ? fz.json_text(scene) : prm_text(scene);
    if (fz.below(3) == 0)
      fz.damage(text, json);
    out.push_back({c, json ? "scene.json" : "scene.prm", text, plate_text});
  }
  return out;
}

// Runs one case in `box`, then puts the box back as it was. Returns what went wrong (empty
// if nothing) and sets `kind` to the outcome.
std::string try_case(const Case& k, const std::string& box, std::uint64_t seed, std::string& kind) {
  const std::set<std::string> before = listing(box);
  std::ofstream(box + "/" + k.name, std::ios::binary) << k.text;
  if (!k.plate_text.empty())
    std::ofstream(box + "/fuzzplate.prm", std::ios::binary) << k.plate_text;
  const std::set<std::string> with_scene = listing(box);
  const auto t0 = std::chrono::steady_clock::now();
  // One case in three saves checkpoints (every 200 steps): a run that ends keeps none.
  std::vector<std::string> argv = {SOFTIMPACT_BIN, "run", k.name, "--max-hours", "0.003"};
  if (k.index % 3 == 0)
    argv.insert(argv.end(), {"--checkpoint-every", "200"});
  const Outcome o = run_child(argv, box, 120);
  const std::string where = "case " + std::to_string(k.index) +
                            " (SOFTIMPACT_FUZZ_SEED=" + std::to_string(seed) + "), " + k.name +
                            ":\n" + k.text +
                            (k.plate_text.empty() ? "" : "\n--- fuzzplate.prm:\n" + k.plate_text) +
                            "\n--- output:\n" + o.output;
  if (std::getenv("SOFTIMPACT_FUZZ_VERBOSE"))
    std::cout << k.index << " exit " << o.code << " after "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
              << " s: " << o.output.substr(0, 300) << "\n";
  std::string wrong;
  auto expect = [&](bool ok, const std::string& what) {
    if (!ok && wrong.empty())
      wrong = what + ": " + where;
  };
  expect(!o.hung, "ran past 120 s");
  expect(o.signal == 0, "ended by signal " + std::to_string(o.signal));
  expect(o.code == 0 || o.code == 2 || o.code == 3, "exit " + std::to_string(o.code));
  expect(!fs::exists(box + "/pwned"), "a value ran a command");
  for (const char* banner : {"Stacktrace", "-------------", "terminate called"})
    expect(o.output.find(banner) == std::string::npos, std::string("printed '") + banner + "'");
  const std::set<std::string> after = listing(box);
  if (o.code == 0) {
    kind = "0: ran";
    for (const std::string& f : after)
      expect(f.find(".checkpoint") == std::string::npos, "a finished run kept its checkpoint");
    // Whatever folder it wrote holds a summary with finite numbers; then it goes.
    for (const std::string& f : after)
      if (!with_scene.count(f) && fs::path(f).filename() == "summary.csv") {
        std::ifstream in(box + "/" + f);
        const std::string s((std::istreambuf_iterator<char>(in)), {});
        expect(s.find("nan") == std::string::npos && s.find("inf") == std::string::npos,
               "a result that is not finite");
      }
  } else {
    kind = std::to_string(o.code) + (o.code == 2 ? ": refused" : ": diverged");
    // One line from softimpact, and nothing left behind.
    std::size_t lines = 0;
    std::istringstream in(o.output);
    for (std::string line; std::getline(in, line);)
      lines += line.rfind("softimpact run:", 0) == 0;
    expect(lines == 1, "not one line of message");
    expect(after == with_scene, "a failed run left files behind");
  }
  for (const std::string& f : after)
    if (!before.count(f) && fs::exists(box + "/" + f)) {
      std::error_code ec;
      fs::remove_all(box + "/" + f, ec);
    }
  return wrong;
}

} // namespace

TEST(Fuzz, MutatedScenesEndInAResultOrACleanRefusal) {
  const char* seed_env = std::getenv("SOFTIMPACT_FUZZ_SEED");
  const char* cases_env = std::getenv("SOFTIMPACT_FUZZ_CASES");
  const std::uint64_t seed = seed_env ? std::strtoull(seed_env, nullptr, 10) : 20261216;
  const int cases = cases_env ? std::atoi(cases_env) : 300;
  const fs::path root = fs::path(::testing::TempDir()) / "softimpact_fuzz";
  fs::remove_all(root);
  const std::string box = (root / "box0").string();
  fs::create_directories(box);
  write_data_files(box);
  const Outcome listed = run_child({SOFTIMPACT_BIN, "parameters"}, box, 60);
  ASSERT_EQ(listed.code, 0) << listed.output;
  std::vector<Entry> entries = listed_entries(listed.output);
  ASSERT_GT(entries.size(), 30u) << listed.output;
  entries.push_back({"Nowhere", "Radius", "", ""}); // no such section
  entries.push_back({"Run", "Tme step", "", ""});   // no such entry
  // The plate's entries (none in a build without the plate).
  const Outcome plate_listed = run_child({SOFTIMPACT_BIN, "plate", "--print-parameters"}, box, 60);
  const std::vector<Entry> plate_entries =
      plate_listed.code == 0 ? listed_entries(plate_listed.output) : std::vector<Entry>{};
  const std::vector<Case> drawn = draw_cases(seed, cases, entries, plate_entries);
  // Two at a time, each in a box of its own (a copy, cache and bag included): the time is
  // mostly process start, which two cores halve.
  const std::string box1 = (root / "box1").string();
  fs::copy(box, box1, fs::copy_options::recursive);
  std::map<std::string, int> tally;
  std::vector<std::string> wrong;
  std::mutex m;
  auto work = [&](std::size_t first, const std::string& where) {
    for (std::size_t k = first; k < drawn.size(); k += 2) {
      std::string kind;
      const std::string w = try_case(drawn[k], where, seed, kind);
      const std::lock_guard<std::mutex> lock(m);
      ++tally[kind];
      if (!w.empty())
        wrong.push_back(w);
    }
  };
  std::thread second(work, 1, box1);
  work(0, box);
  second.join();
  for (std::size_t k = 0; k < wrong.size() && k < 5; ++k)
    ADD_FAILURE() << wrong[k];
  std::ostringstream summary;
  for (const auto& [k, n] : tally)
    summary << "  " << k << ": " << n;
  std::cout << cases << " mutated scenes (seed " << seed << "):" << summary.str() << "\n";
  EXPECT_GT(tally["0: ran"], cases / 20) << "the mutations refuse nearly everything";
}

namespace {

// Whether a failed command's output is the one line it owes (`softimpact <command>: ...`).
bool one_message_line(const std::string& output, const std::string& command) {
  std::size_t lines = 0;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);)
    lines += line.rfind("softimpact " + command + ":", 0) == 0;
  return lines == 1;
}

bool banner_in(const std::string& output) {
  for (const char* banner : {"Stacktrace", "-------------", "terminate called", "PETSC ERROR"})
    if (output.find(banner) != std::string::npos)
      return true;
  return false;
}

// Regular files under dir (a failed command may leave an empty folder, never a file).
std::set<std::string> files_under(const std::string& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().string().find("/cache") == std::string::npos)
      out.insert(fs::relative(e.path(), dir).string());
  return out;
}

// The plate entries a mutation may set: not those that only make a run longer (the mesh's
// size, the end time, the number of modes), which the plate command does not bound by time.
bool cheap_to_mutate(const Entry& e) {
  return e.section != "Mesh" && e.key != "End time" && e.key != "Number of modes" &&
         e.key != "Frequency cut-off" && e.key != "Output every" && e.key != "Output directory";
}

} // namespace

TEST(Fuzz, MutatedPlateFilesEndInAResultOrACleanRefusal) {
  // `softimpact plate` on a coarse aluminium coupon with one to three entries mutated (one
  // file in four damaged as text too): a result with finite numbers, or one line and exit 2
  // (bad input) or 3 (not finite), no signal, hang or banner, and no file from a failure.
  const fs::path root = fs::path(::testing::TempDir()) / "softimpact_fuzz_plate";
  fs::remove_all(root);
  fs::create_directories(root);
  const Outcome listed = run_child({SOFTIMPACT_BIN, "plate", "--print-parameters"}, root, 60);
  if (listed.code != 0)
    GTEST_SKIP() << "this build has no deal.II plate";
  std::vector<Entry> entries;
  for (const Entry& e : listed_entries(listed.output))
    if (cheap_to_mutate(e))
      entries.push_back(e);
  ASSERT_GT(entries.size(), 20u) << listed.output;
  const char* seed_env = std::getenv("SOFTIMPACT_FUZZ_SEED");
  const std::uint64_t seed = seed_env ? std::strtoull(seed_env, nullptr, 10) : 20261224;
  Fuzzer fz(seed);
  std::map<std::string, int> tally;
  for (int c = 0; c < 40; ++c) {
    Sections plate = {
        {"Material", {{"Type", "isotropic"}}},
        {"Mesh", {{"Cells x", "4"}, {"Cells y", "3"}}},
        {"Run",
         {{"Analysis", fz.any({"static", "modal", "transient"})}, {"Output directory", "pout"}}},
        {"Transient", {{"End time", "2e-5"}}}};
    for (std::size_t k = 0, n = 1 + fz.below(3); k < n; ++k) {
      const Entry& e = entries[fz.below(entries.size())];
      plate[e.section][e.key] = fz.value(e);
    }
    std::string text = prm_text(plate);
    if (fz.below(4) == 0)
      fz.damage(text, false);
    const std::string box = (root / ("case" + std::to_string(c))).string();
    fs::create_directories(box);
    std::ofstream(box + "/p.prm", std::ios::binary) << text;
    const Outcome o = run_child({SOFTIMPACT_BIN, "plate", "p.prm"}, box, 120);
    const std::string where = "plate case " + std::to_string(c) +
                              " (SOFTIMPACT_FUZZ_SEED=" + std::to_string(seed) + "):\n" + text +
                              "\n--- output:\n" + o.output;
    EXPECT_FALSE(o.hung) << "ran past 120 s: " << where;
    EXPECT_EQ(o.signal, 0) << where;
    EXPECT_TRUE(o.code == 0 || o.code == 2 || o.code == 3) << "exit " << o.code << ": " << where;
    EXPECT_FALSE(banner_in(o.output)) << where;
    const std::set<std::string> files = files_under(box);
    if (o.code == 0) {
      for (const std::string& f : files)
        if (fs::path(f).extension() == ".csv") {
          std::ifstream in(box + "/" + f);
          const std::string s((std::istreambuf_iterator<char>(in)), {});
          EXPECT_TRUE(s.find("nan") == std::string::npos && s.find("inf") == std::string::npos)
              << f << " holds a number that is not finite: " << where;
        }
    } else if (o.code > 0) {
      EXPECT_TRUE(one_message_line(o.output, "plate")) << where;
      EXPECT_EQ(files, std::set<std::string>{"p.prm"}) << "a failed run left files: " << where;
    }
    ++tally[std::to_string(o.code)];
    fs::remove_all(box);
  }
  std::cout << "40 mutated plate files (seed " << seed << "):";
  for (const auto& [code, n] : tally)
    std::cout << "  exit " << code << ": " << n;
  std::cout << "\n";
  EXPECT_GT(tally["0"], 4) << "the mutations refuse nearly everything";
}

TEST(Fuzz, DamagedCheckpointsAreRefusedByNameOrResumeToTheSameBits) {
  // A checkpoint of the tiny scene, killed at step 1500, then one of its files damaged (a
  // byte flipped, cut, lengthened, removed, or swapped for another of its files) and resumed:
  // refused in one line (exit 2), the folder kept, or resumed to the summary and force
  // history of the run that was never stopped (wall times apart).
  const fs::path root = fs::path(::testing::TempDir()) / "softimpact_fuzz_resume";
  fs::remove_all(root);
  const std::string box = root.string();
  fs::create_directories(box);
  std::ofstream(box + "/tiny.prm") << prm_text(tiny_scene());
  Outcome o = run_child({SOFTIMPACT_BIN, "run", "tiny.prm", "--out", "whole"}, box, 120);
  ASSERT_EQ(o.code, 0) << o.output;
  ::setenv("SOFTIMPACT_TEST_KILL_AT_STEP", "1500", 1);
  o = run_child({SOFTIMPACT_BIN, "run", "tiny.prm", "--out", "killed", "--checkpoint-every", "500"},
                box, 120);
  ::unsetenv("SOFTIMPACT_TEST_KILL_AT_STEP");
  ASSERT_TRUE(fs::exists(box + "/killed.checkpoint/run.state")) << o.output;
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  auto without_wall_times = [&](const std::string& dir) {
    std::string s = bytes(dir + "/summary.csv");
    s = s.substr(0, s.rfind(',', s.rfind(',', s.size() - 2))); // the last column: wall seconds
    return s + bytes(dir + "/force.csv");
  };
  const std::string whole = without_wall_times(box + "/whole");
  std::vector<std::string> names;
  // The folder is bound to its output folder: each case resumes `killed` from a fresh copy.
  fs::rename(box + "/killed.checkpoint", box + "/pristine");
  for (const auto& e : fs::directory_iterator(box + "/pristine"))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  Fuzzer fz(20261224);
  std::map<std::string, int> tally;
  for (int c = 0; c < 30; ++c) {
    fs::remove_all(box + "/killed");
    fs::remove_all(box + "/killed.checkpoint");
    fs::copy(box + "/pristine", box + "/killed.checkpoint", fs::copy_options::recursive);
    const std::string name = names[fz.below(names.size())];
    const std::string file = box + "/killed.checkpoint/" + name;
    std::string t = bytes(file);
    const std::size_t how = fz.below(5);
    if (how == 0 && !t.empty())
      t[fz.below(t.size())] ^= static_cast<char>(1 + fz.below(255));
    else if (how == 1)
      t.resize(fz.below(t.size() + 1));
    else if (how == 2)
      t += fz.any(values);
    else if (how == 4)
      t = bytes(box + "/pristine/" + names[fz.below(names.size())]);
    if (how == 3)
      fs::remove(file);
    else
      std::ofstream(file, std::ios::binary | std::ios::trunc) << t;
    o = run_child({SOFTIMPACT_BIN, "run", "--resume", "killed"}, box, 120);
    const std::string where = "case " + std::to_string(c) + ": " + name + " damaged (" +
                              std::to_string(how) + ")\n--- output:\n" + o.output;
    EXPECT_FALSE(o.hung) << where;
    EXPECT_EQ(o.signal, 0) << where;
    EXPECT_FALSE(banner_in(o.output)) << where;
    if (o.code == 0) {
      EXPECT_EQ(without_wall_times(box + "/killed"), whole) << where;
      ++tally["resumed to the same bits"];
    } else {
      EXPECT_EQ(o.code, 2) << where;
      EXPECT_TRUE(one_message_line(o.output, "run")) << where;
      EXPECT_FALSE(fs::exists(box + "/killed")) << where;
      ++tally["refused"];
    }
  }
  std::cout << "30 damaged checkpoints:";
  for (const auto& [kind, n] : tally)
    std::cout << "  " << kind << ": " << n;
  std::cout << "\n";
}
