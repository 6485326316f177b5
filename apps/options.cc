#include "apps/commands.h"
#include "coupling/job_ranks.h"
#include "studies/coupled_experiment.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace softimpact::app {

Options::Options(const Args& args, const std::vector<std::string>& with_value,
                 const std::vector<std::string>& flags, int max_positional) {
  auto listed = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) == 0) {
      if (listed(with_value, a)) {
        if (i + 1 >= args.size())
          throw UsageError("option " + a + " needs a value");
        values_.emplace_back(a, args[++i]);
      } else if (listed(flags, a)) {
        values_.emplace_back(a, "1");
      } else {
        std::string allowed;
        for (const auto& o : with_value)
          allowed += " " + o + " VALUE";
        for (const auto& o : flags)
          allowed += " " + o;
        throw UsageError("unknown option '" + a +
                         "'; allowed:" + (allowed.empty() ? " none" : allowed));
      }
    } else {
      if (static_cast<int>(positional_.size()) >= max_positional)
        throw UsageError("unexpected argument '" + a + "'");
      positional_.push_back(a);
    }
  }
}

bool Options::has(const std::string& name) const {
  for (const auto& [k, v] : values_)
    if (k == name)
      return true;
  return false;
}

std::string Options::get(const std::string& name, const std::string& fallback) const {
  std::string out = fallback;
  for (const auto& [k, v] : values_)
    if (k == name)
      out = v;
  return out;
}

// A bound as a user typed it: whole numbers in full (2147483647, not 2.14748e+09).
static std::string bound_text(double b) {
  std::ostringstream o;
  if (b == std::floor(b) && std::abs(b) < 9.0e15)
    o << static_cast<long long>(b);
  else
    o << b;
  return o.str();
}

static double parse_number(const std::string& name, const std::string& s, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream o;
    o << "option " << name << ": '" << s << "' is not a number in [" << bound_text(lo) << ", "
      << bound_text(hi) << "]";
    throw UsageError(o.str());
  }
  return v;
}

double Options::get_double(const std::string& name, double fallback, double lo, double hi) const {
  return has(name) ? parse_number(name, get(name), lo, hi) : fallback;
}

long Options::get_whole(const std::string& name, long fallback, long lo, long hi) const {
  if (!has(name))
    return fallback;
  const double v = parse_number(name, get(name), static_cast<double>(lo), static_cast<double>(hi));
  if (v != std::floor(v))
    throw UsageError("option " + name + ": '" + get(name) + "' is not a whole number in [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<long>(v);
}

std::vector<double> Options::get_double_list(const std::string& name, std::vector<double> fallback,
                                             double lo, double hi) const {
  if (!has(name))
    return fallback;
  std::vector<double> out;
  std::stringstream ss(get(name));
  std::string item;
  while (std::getline(ss, item, ','))
    out.push_back(parse_number(name, item, lo, hi));
  if (out.empty())
    throw UsageError("option " + name + " needs a comma-separated list");
  return out;
}

std::vector<int> Options::get_int_list(const std::string& name, std::vector<int> fallback, int lo,
                                       int hi) const {
  std::vector<int> out;
  for (double v : get_double_list(name, {}, lo, hi)) {
    if (v != std::floor(v))
      throw UsageError("option " + name + ": " + std::to_string(v) + " is not a whole number");
    out.push_back(static_cast<int>(v));
  }
  return has(name) ? out : fallback;
}

Scene study_scene(const Options& o, std::string& path) {
  path = o.has("--scene") ? o.get("--scene") : default_coupled_scene();
  Scene s = read_scene(path);
  if (o.has("--cache-dir"))
    s.cache_directory = o.get("--cache-dir");
  return s;
}

std::vector<int> distinct_seeds(const Options& o, int fallback) {
  std::vector<int> seeds =
      o.get_int_list("--seeds", {fallback}, 0, std::numeric_limits<int>::max());
  for (std::size_t a = 0; a < seeds.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (seeds[a] == seeds[b])
        throw UsageError("--seeds lists " + std::to_string(seeds[a]) +
                         " twice (allowed: distinct seeds, each a whole number >= 0)");
  return seeds;
}

CheckpointPolicy checkpoint_policy(const Options& o) {
  return o.has("--checkpoint-every") ? coupling::checkpoint_policy(o.get("--checkpoint-every"))
                                     : CheckpointPolicy{};
}

void check_fits_here(const Options& o, const std::vector<RunDemand>& runs, int jobs,
                     const std::string& out) {
  const double hours = o.get_double("--max-hours", 48, 1e-6, 1e6);
  if (!o.has("--no-limits"))
    check_fits(runs, jobs, machine_limits(out, hours));
}

void one_rank_only(const std::string& what) {
  const int ranks = coupling::launched_ranks();
  if (ranks > 1)
    throw UsageError(what + " under mpirun on " + std::to_string(ranks) +
                     " ranks: each rank would write the same output (allowed: one rank; "
                     "mpirun spreads the plate's dofs of a run with Target/Type = plate, modal "
                     "plate or auto, and the bags of paper --seeds and coupled --seeds)");
}

} // namespace softimpact::app
