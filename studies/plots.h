#pragma once
// The program's own files beside it (share/softimpact next to its bin/: the plotting scripts
// and the default coupled scene), and the charts drawn by those scripts.
#include <string>
#include <vector>

namespace softimpact::studies {

// The folder of the running program.
std::string executable_dir();

// A file of share/softimpact next to the running program's folder.
std::string shared_file(const std::string& name);

// Runs the plotting script `name` (in share/softimpact) with args; returns false with a
// warning if python/matplotlib is missing or the script fails.
bool run_plot(const std::string& name, const std::vector<std::string>& args);

} // namespace softimpact::studies
