#!/usr/bin/env bash
# The DEM, coupling and command-line tests (the scene fuzzer among them) under AddressSanitizer
# and UndefinedBehaviorSanitizer: the second step of the README's test command and of CI.
# The build leaves the plate out (SOFTIMPACT_WITH_FEM=OFF): deal.II's code is not ours to
# instrument, and the plate's tests run in the plain build.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build-asan}
cmake -S . -B "$dir" -DSOFTIMPACT_SANITIZE=ON -DSOFTIMPACT_WITH_FEM=OFF -DSOFTIMPACT_WERROR=ON \
  -DCMAKE_BUILD_TYPE=Release # optimised (the sanitizer option adds -g); deal.II takes Debug or Release only
cmake --build "$dir" -j2
# OpenMPI and PETSc keep their allocations to the end of the process: no leak detection.
ASAN_OPTIONS=detect_leaks=0 ctest --test-dir "$dir" -L "dem|coupling|apps" --output-on-failure -j2
