#!/usr/bin/env bash
# The DEM, coupling and command-line tests (the scene fuzzer among them) under AddressSanitizer
# and UndefinedBehaviorSanitizer: the second step of the README's test command and of CI.
# The build leaves the plate out (SOFTIMPACT_WITH_FEM=OFF): deal.II's code is not ours to
# instrument, and the plate's tests run in the plain build. It also shows that such a build
# needs no deal.II.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build-asan}
cmake -S . -B "$dir" -DSOFTIMPACT_SANITIZE=ON -DSOFTIMPACT_WITH_FEM=OFF -DSOFTIMPACT_WERROR=ON \
  -DCMAKE_BUILD_TYPE=Release # optimised; the sanitizer option adds -g
cmake --build "$dir" -j2
# Without the plate nothing needs deal.II (README): no object includes one of its headers (the
# compiler's dependency files say which headers each object read), and the program links none of
# deal.II, PETSc or MPI.
included=$(find "$dir" -name '*.o.d' -exec grep -l 'deal\.II/' {} + || true)
if [ -n "$included" ]; then
  echo "sanitizer-tests: the build without the plate includes deal.II headers in: $included" >&2
  exit 1
fi
if ldd "$dir/bin/softimpact" | grep -E 'deal|petsc|libmpi'; then
  echo "sanitizer-tests: softimpact built without the plate links the libraries above" >&2
  exit 1
fi
# Without the plate no library keeps its allocations to the end of the process (OpenMPI and PETSc
# do), so a leak is an error too.
ASAN_OPTIONS=detect_leaks=1 ctest --test-dir "$dir" -L "dem|coupling|studies|apps|house" --output-on-failure -j2
