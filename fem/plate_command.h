// `softimpact plate FILE.prm`: static, modal or transient run of the plate on its own.
#pragma once

namespace softimpact::fem {
// argv is the full program argv: argv[1] == "plate", argv[2] the .prm file or
// --print-parameters. Initialises MPI itself; returns the exit code.
int plate_command(int argc, char** argv);
} // namespace softimpact::fem
