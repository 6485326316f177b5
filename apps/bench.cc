// `softimpact bench`: DEM throughput, side by side with LAMMPS on the same bag; thread and size
// scaling; memory (studies/throughput_bench.h).
#include "apps/commands.h"
#include "coupling/result_folder.h"
#include "studies/throughput_bench.h"

#include <algorithm>
#include <iostream>

namespace softimpact::app {

using studies::ThroughputBench;

namespace {

// Every figure is a ratio to the one-thread run (LAMMPS runs on one core), so the list
// starts with it; each count once, in increasing order, gives each its own column.
void check_thread_counts(const std::vector<int>& threads) {
  bool increasing = !threads.empty() && threads.front() == 1;
  for (std::size_t k = 1; k < threads.size(); ++k)
    increasing = increasing && threads[k] > threads[k - 1];
  if (increasing)
    return;
  std::string given;
  for (int th : threads)
    given += (given.empty() ? "" : ",") + std::to_string(th);
  throw UsageError("option --threads: " + given +
                   " is not allowed; give increasing thread counts that start with 1 (the "
                   "run every figure is compared with), e.g. 1,2");
}

ThroughputBench bench_options(const Args& args) {
  const Options o(args,
                  {"--out", "--tests", "--threads", "--radii", "--size-steps", "--size-rounds",
                   "--cache-dir", "--repeats"},
                  {"--no-lammps"}, 0);
  if (!o.has("--out"))
    throw UsageError("--out DIR is required");
  ThroughputBench b;
  b.dir = o.get("--out");
  check_output_directory(b.dir, "--out");
  b.tests = o.get_int_list("--tests", {3, 4}, 1, 7);
  b.threads = o.get_int_list("--threads", {1, 2}, 1, 256);
  check_thread_counts(b.threads);
  b.radii = o.get_double_list("--radii", {9, 17, 23, 40}, 1, 200);
  b.size_steps = static_cast<long>(o.get_whole("--size-steps", 3000, 10, 1e8));
  b.size_rounds = static_cast<int>(o.get_whole("--size-rounds", 3, 1, 100));
  b.repeats = static_cast<int>(o.get_whole("--repeats", 2, 1, 20));
  b.lammps = !o.has("--no-lammps");
  b.base = default_scene();
  if (o.has("--cache-dir"))
    b.base.cache_directory = o.get("--cache-dir");
  // Cubes compact with every thread asked for (their bits do not depend on it).
  b.base.threads = *std::max_element(b.threads.begin(), b.threads.end());
  return b;
}

} // namespace

int bench_command(const Args& args) {
  one_rank_only("bench");
  std::cout << studies::run_throughput_bench(bench_options(args));
  return 0;
}

} // namespace softimpact::app
