// `softimpact plate FILE.prm`: static, modal or transient run of the plate on its own.
#pragma once
#include <functional>
#include <string>

namespace softimpact::fem {
// Writes `text` as the file `path`, whole or not at all (the caller's: the program passes
// dem::write_atomically, so fem/ needs nothing of dem/); called on rank 0 only.
using FileWriter = std::function<void(const std::string& path, const std::string& text)>;

// argv is the full program argv: argv[1] == "plate", argv[2] the .prm file or
// --print-parameters. Initialises MPI itself; returns the exit code.
int plate_command(int argc, char** argv, const FileWriter& write_file);
} // namespace softimpact::fem
