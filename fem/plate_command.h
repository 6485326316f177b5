// `softimpact plate FILE.prm`: static, modal or transient run of the plate on its own.
#pragma once
#include "fem/plate_parameters.h"

#include <functional>
#include <string>

namespace softimpact::fem {
// Writes `text` as the file `path`, whole or not at all (the caller's: the program passes
// dem::write_atomically, so fem/ needs nothing of dem/); called on rank 0 only.
using FileWriter = std::function<void(const std::string& path, const std::string& text)>;

// Called on rank 0 with the file's parameters before anything is built: throws (a message of
// one line) when the plate surely does not fit this machine; the command then exits with 2.
using FitCheck = std::function<void(const PlateParameters&)>;

// argv is the full program argv: argv[1] == "plate", argv[2] the .prm file or
// --print-parameters, argv[3] optionally --no-limits (fits is not called). Initialises MPI
// itself; returns the exit code.
int plate_command(int argc, char** argv, const FileWriter& write_file, const FitCheck& fits = {});
} // namespace softimpact::fem
