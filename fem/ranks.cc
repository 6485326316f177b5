#include "fem/ranks.h"

#include <deal.II/base/mpi.h>

#include <petscsys.h>

#include <signal.h>

namespace softimpact::fem {

void ensure_mpi() {
  int ready = 0;
  MPI_Initialized(&ready);
  if (ready)
    return;
  static int argc = 1;
  static char name[] = "softimpact";
  static char* args[] = {name, nullptr};
  static char** argv = args;
  // PETSc puts its own handlers on SIGINT and SIGTERM (an abort with a banner); the
  // process's own (a clean stop, coupling/stop_request.h) are put back.
  struct sigaction interrupt {
  }, terminate{};
  sigaction(SIGINT, nullptr, &interrupt);
  sigaction(SIGTERM, nullptr, &terminate);
  // Finalised at exit, after every plate (local objects) is gone.
  static dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  quiet_petsc_errors();
  sigaction(SIGINT, &interrupt, nullptr);
  sigaction(SIGTERM, &terminate, nullptr);
}

void quiet_petsc_errors() {
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
}

int process_rank() {
  ensure_mpi();
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

int process_count() {
  ensure_mpi();
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

int processes_on_this_machine() {
  ensure_mpi();
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
  int size = 1;
  MPI_Comm_size(local, &size);
  MPI_Comm_free(&local);
  return size;
}

bool on_every_rank(bool condition) {
  ensure_mpi();
  int mine = condition ? 1 : 0, all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
  return all != 0;
}

std::string from_rank_zero(const std::string& text) {
  ensure_mpi();
  unsigned long n = text.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG, 0, MPI_COMM_WORLD);
  std::string out = process_rank() == 0 ? text : std::string(n, '\0');
  MPI_Bcast(out.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  return out;
}

std::vector<std::string> gathered_at_rank_zero(const std::string& text) {
  ensure_mpi();
  const int ranks = process_count(), me = process_rank();
  int n = static_cast<int>(text.size());
  std::vector<int> sizes(me == 0 ? ranks : 0), offsets(sizes.size());
  MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  int total = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    offsets[r] = total;
    total += sizes[r];
  }
  std::string all(static_cast<std::size_t>(total), '\0');
  MPI_Gatherv(text.data(), n, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  std::vector<std::string> out;
  for (std::size_t r = 0; r < sizes.size(); ++r)
    out.push_back(
        all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(sizes[r])));
  return out;
}

} // namespace softimpact::fem
