#include "coupling/job_ranks.h"

#ifdef SOFTIMPACT_HAVE_MPI
#include "fem/ranks.h"
#endif

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace softimpact::coupling {

namespace {
// OpenMPI's mpirun and MPICH's hydra: the variables naming the job's size.
constexpr const char* size_variables[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"};
// And every prefix of what they set for their ranks (PMIx's server address among them).
constexpr const char* launcher_prefixes[] = {"OMPI_",  "PMIX_", "PMI_",     "OPAL_",
                                             "HYDRA_", "HYDI_", "MPI_LOCAL"};
} // namespace

int launched_ranks() {
  for (const char* name : size_variables)
    if (const char* n = std::getenv(name))
      return std::max(1, std::atoi(n));
  return 0;
}

bool is_launcher_entry(const char* entry) {
  for (const char* p : launcher_prefixes)
    if (std::strncmp(entry, p, std::strlen(p)) == 0)
      return std::strncmp(entry, "OMPI_ALLOW_RUN_AS_ROOT", 22) != 0; // root's consent stays
  return false;
}

void on_every_job_rank_or_throw(const std::exception_ptr& mine, const std::string& command) {
  if (on_every_job_rank(!mine))
    return;
  if (mine)
    std::rethrow_exception(mine);
  throw std::runtime_error(command + ": another rank's part failed (its message above)");
}

#ifdef SOFTIMPACT_HAVE_MPI
int job_size() {
  return launched_ranks() > 1 ? fem::process_count() : 1;
}
int job_rank() {
  return job_size() > 1 ? fem::process_rank() : 0;
}
int job_ranks_here() {
  return job_size() > 1 ? fem::processes_on_this_machine() : 1;
}
bool on_every_job_rank(bool condition) {
  return job_size() > 1 ? fem::on_every_rank(condition) : condition;
}
std::string from_first_job_rank(const std::string& text) {
  return job_size() > 1 ? fem::from_rank_zero(text) : text;
}
std::vector<std::string> gathered_at_first_job_rank(const std::string& text) {
  return job_size() > 1 ? fem::gathered_at_rank_zero(text) : std::vector<std::string>{text};
}
#else
int job_size() {
  if (const int n = launched_ranks(); n > 1)
    throw std::invalid_argument("mpirun started " + std::to_string(n) +
                                " ranks, but this build has no MPI (it comes with the plate: "
                                "configure with SOFTIMPACT_WITH_FEM=ON, or run on one process)");
  return 1;
}
int job_rank() {
  job_size();
  return 0;
}
int job_ranks_here() {
  return job_size();
}
bool on_every_job_rank(bool condition) {
  job_size();
  return condition;
}
std::string from_first_job_rank(const std::string& text) {
  job_size();
  return text;
}
std::vector<std::string> gathered_at_first_job_rank(const std::string& text) {
  job_size();
  return {text};
}
#endif

std::vector<std::size_t> this_ranks_share(std::size_t count) {
  std::vector<std::size_t> mine;
  for (auto k = static_cast<std::size_t>(job_rank()); k < count;
       k += static_cast<std::size_t>(job_size()))
    mine.push_back(k);
  return mine;
}

} // namespace softimpact::coupling
