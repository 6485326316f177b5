#include "studies/child_process.h"
#include "coupling/stop_request.h"

#include "coupling/job_ranks.h"

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace softimpact::studies {

using namespace coupling;

namespace {
// The environment a child starts with: this process's, less what mpirun set for its ranks (a
// child of a rank is a process of its own: a run that builds a plate starts MPI on itself),
// and this process's id as its parent's (a softimpact child stops when its parent dies).
std::vector<char*> child_environment() {
  static const std::string parent = std::string(parent_variable) + "=" + std::to_string(::getpid());
  std::vector<char*> env;
  const bool launched = coupling::launched_ranks() > 0;
  const std::string own = std::string(parent_variable) + "=";
  for (char** e = environ; *e; ++e)
    if ((!launched || !coupling::is_launcher_entry(*e)) && std::string(*e).rfind(own, 0) != 0)
      env.push_back(*e);
  env.push_back(const_cast<char*>(parent.c_str()));
  env.push_back(nullptr);
  return env;
}
} // namespace

int run_program(const std::vector<std::string>& argv, const std::string& working_directory,
                bool quiet, const std::string& log_file) {
  if (argv.empty())
    return not_started;
  stop_if_asked(); // a child started now would never hear of the stop
  std::vector<char*> args;
  for (const std::string& a : argv)
    args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!working_directory.empty())
    posix_spawn_file_actions_addchdir_np(&actions, working_directory.c_str());
  if (quiet || !log_file.empty()) {
    const char* to = quiet ? "/dev/null" : log_file.c_str();
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, to, O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  }
  pid_t pid = 0;
  std::vector<char*> env = child_environment();
  const int started = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0)
    return not_started;
  int status = 0;
  bool passed_on = false;
  {
    const StopPassedOn pass(pid); // the child stops too, and cleans up after itself
    while (waitpid(pid, &status, 0) < 0) {
      if (errno != EINTR)
        return lost;
      if (stop_signal() && !passed_on && !pass.by_the_handler()) {
        ::kill(pid, stop_signal());
        passed_on = true;
      }
    }
  }
  stop_if_asked();
  if (WIFSIGNALED(status))
    return -WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : lost;
}

std::string how_it_ended(int status) {
  if (status == not_started)
    return "could not start";
  if (status == lost)
    return "could not be waited for";
  if (status < 0)
    return "killed by signal " + std::to_string(-status) + " (" + ::strsignal(-status) + ")";
  return "exit " + std::to_string(status);
}

bool on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path || name.empty() || name.find('/') != std::string::npos)
    return false;
  std::istringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && ::access((dir + "/" + name).c_str(), X_OK) == 0)
      return true;
  return false;
}

void stop_with_parent() {
  const char* parent = std::getenv(parent_variable);
  if (!parent)
    return;
  // SIGTERM when the parent dies (a killed `coupled`): the run saves its state and stops,
  // instead of running on beside the command that resumes it.
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (std::to_string(::getppid()) != parent) // it died before the line above
    std::raise(SIGTERM);
}

} // namespace softimpact::studies
