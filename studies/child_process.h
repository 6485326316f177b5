#pragma once
// Child processes (the plotting scripts, LAMMPS) start from an argument vector: no shell ever
// parses a path or a value, so a directory named `x'; rm -rf ~; '` is just a directory.
#include <string>
#include <vector>

namespace softimpact::studies {

// Runs argv[0] (looked up on the PATH when it has no slash) with argv, in working_directory
// if not empty, with its standard output and error sent to /dev/null if quiet, or else to
// log_file if one is named (made or truncated); waits for it. Returns its exit status (0 to
// 255), minus the signal's number if a signal ended it, not_started, or lost (started, but
// waitpid failed: its end is unknown). A stop asked for (coupling/stop_request.h) before the start
// throws Stopped and starts nothing; one asked for while it waits is passed on to the child,
// and throws Stopped once the child has ended. Under mpirun the child
// does not inherit the launcher's variables: it is a process of its own, not another copy of
// this rank.
int run_program(const std::vector<std::string>& argv, const std::string& working_directory = "",
                bool quiet = false, const std::string& log_file = "");
constexpr int not_started = -1000;
constexpr int lost = -1001;

// run_program's status in words, for messages: "exit 3", "killed by signal 9 (Killed)",
// "could not start", "could not be waited for".
std::string how_it_ended(int status);

// Whether an executable of this name is on the PATH.
bool on_path(const std::string& name);

// The variable that gives a child its parent's process id.
constexpr const char* parent_variable = "SOFTIMPACT_PARENT_PID";
// In a softimpact started by run_program: SIGTERM once its parent has died (call at the start,
// after the stop signals' handlers are in place).
void stop_with_parent();

} // namespace softimpact::studies
