#pragma once
// SIGINT, SIGTERM, SIGHUP and SIGQUIT ask a command to stop. The handler only records the signal;
// the runs look at it between steps (and a waiting parent passes it on to its child), then stop by
// throwing Stopped, so that every result folder's stage is removed on the way out and the previous
// result stays as it was.
#include <stdexcept>
#include <string>

namespace softimpact::coupling {

struct Stopped : std::runtime_error {
  // kept: what the output directory holds now; note: what else was kept (a checkpoint).
  explicit Stopped(int signal, const std::string& note = "",
                   const std::string& kept = "the output directory keeps its previous result");
  int signal;
  std::string note;
};

// Installs the handlers (once, at the start of main).
void catch_stop_signals();
// The signal that asked to stop, or 0.
int stop_signal();
// Throws Stopped once a stop was asked for.
void stop_if_asked();

// While it lives, a stop signal is passed on to the child process `pid` by the handler itself:
// the signal interrupts one thread of a command, and the child that another thread waits for
// must hear of it too. A stop that came before it was made is passed on at once.
class StopPassedOn {
public:
  explicit StopPassedOn(int pid);
  ~StopPassedOn();
  StopPassedOn(const StopPassedOn&) = delete;
  StopPassedOn& operator=(const StopPassedOn&) = delete;
  // Whether the handler passes it on (false once more children live at once than it keeps).
  bool by_the_handler() const;

private:
  int slot_;
};

} // namespace softimpact::coupling
