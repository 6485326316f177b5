#pragma once
// The DEM's throughput benchmark (`softimpact bench`): our runs side by side with LAMMPS
// (Debian's `lmp`, when installed) on the same bag, laws, dt and step count; thread and size
// scaling; memory. A benchmark, not a test: the ratios come from runs made one after the other
// in one call, and the report names the machine.
#include "coupling/scene.h"

#include <string>
#include <vector>

namespace softimpact::studies {

// What the bench runs.
struct ThroughputBench {
  std::string dir;
  std::vector<int> tests, threads;
  std::vector<double> radii;
  long size_steps = 0;
  int size_rounds = 0, repeats = 0;
  bool lammps = true;
  coupling::Scene base;
};

// Runs it; writes dir/bench.md and returns its text.
std::string run_throughput_bench(const ThroughputBench& b);

} // namespace softimpact::studies
