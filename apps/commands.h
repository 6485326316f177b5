#pragma once
// The subcommands of `softimpact`. Each takes the arguments after its name and returns the
// exit code; bad input throws UsageError (exit 2).
#include "coupling/checkpoints.h"
#include "coupling/resources.h"
#include "coupling/scene.h"

#include <string>
#include <vector>

namespace softimpact::studies {}

namespace softimpact::app {

// The commands are the top layer: they call the libraries by their names.
using namespace softimpact::coupling;
using namespace softimpact::studies;

using Args = std::vector<std::string>;

int build_command(const Args& args);
int run_command(const Args& args);
int paper_command(const Args& args);
int sweep_command(const Args& args);
int bench_command(const Args& args);
int coupled_command(const Args& args);
int threshold_command(const Args& args);
int convergence_command(const Args& args);

// Small option parser: --name value pairs and flags, with a clear error for anything else.
class Options {
public:
  Options(const Args& args, const std::vector<std::string>& with_value,
          const std::vector<std::string>& flags, int max_positional);
  bool has(const std::string& name) const;
  std::string get(const std::string& name, const std::string& fallback = "") const;
  double get_double(const std::string& name, double fallback, double lo, double hi) const;
  // A whole number in [lo, hi] (1.5 is refused, not truncated).
  long get_whole(const std::string& name, long fallback, long lo, long hi) const;
  std::vector<int> get_int_list(const std::string& name, std::vector<int> fallback, int lo,
                                int hi) const;
  std::vector<double> get_double_list(const std::string& name, std::vector<double> fallback,
                                      double lo, double hi) const;
  const std::vector<std::string>& positional() const { return positional_; }

private:
  std::vector<std::pair<std::string, std::string>> values_;
  std::vector<std::string> positional_;
};

// A study's scene: --scene FILE or the default coupled scene, read, with --cache-dir applied;
// its path into `path`.
Scene study_scene(const Options& o, std::string& path);

// --seeds S1,S2,..: bag seeds, each a whole number >= 0, none twice; {fallback} without it.
std::vector<int> distinct_seeds(const Options& o, int fallback);

// Refuses, before any work, a command that mpirun started on several ranks where every rank
// would write the same output folder; `what` names it ("build", "run with Target/Type = ...").
void one_rank_only(const std::string& what);

// --checkpoint-every N or Ns; off without it.
CheckpointPolicy checkpoint_policy(const Options& o);

// The resource check as the commands that run take it (coupling/resources.h): against
// machine_limits(out, --max-hours H, default 48), or none with --no-limits.
void check_fits_here(const Options& o, const std::vector<RunDemand>& runs, int jobs,
                     const std::string& out);

} // namespace softimpact::app
