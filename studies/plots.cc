#include "studies/plots.h"

#include "studies/child_process.h"

#include <filesystem>
#include <iostream>

namespace softimpact::studies {

namespace fs = std::filesystem;

std::string executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

std::string shared_file(const std::string& name) {
  return executable_dir() + "/../share/softimpact/" + name;
}

bool run_plot(const std::string& name, const std::vector<std::string>& args) {
#ifdef SOFTIMPACT_PYTHON
  const std::string python = SOFTIMPACT_PYTHON;
#else
  const std::string python;
#endif
  const std::string script = shared_file(name);
  if (python.empty() || !fs::exists(script)) {
    std::cerr << "warning: cannot draw " << name
              << " (no python3 with matplotlib found at build time, or script missing)\n";
    return false;
  }
  std::vector<std::string> argv = {python, script};
  argv.insert(argv.end(), args.begin(), args.end());
  const int rc = run_program(argv);
  if (rc != 0)
    std::cerr << "warning: plotting script " << name << " failed (" << how_it_ended(rc) << ")\n";
  return rc == 0;
}

} // namespace softimpact::studies
