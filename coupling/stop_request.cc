#include "coupling/stop_request.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <string>
#include <sys/types.h>
#include <unistd.h>

namespace softimpact::coupling {

namespace {

volatile std::sig_atomic_t asked = 0;

// The children to pass a stop on to (0: a free slot); lock-free atomics, which a handler may read.
constexpr int max_children = 64;
std::atomic<int> children[max_children];
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void record_stop(int signal) {
  const int interrupted = errno; // kill() may set it under the code the signal interrupted
  asked = signal;
  for (std::atomic<int>& child : children)
    if (const int pid = child.load(); pid > 0)
      ::kill(pid, signal);
  errno = interrupted;
}

// SIGHUP (the terminal closed) and SIGQUIT ask to stop as SIGTERM does: the state is saved and
// the stage removed, rather than the process ending where it stands.
const char* signal_name(int s) {
  switch (s) {
  case SIGINT:
    return "SIGINT";
  case SIGHUP:
    return "SIGHUP";
  case SIGQUIT:
    return "SIGQUIT";
  default:
    return "SIGTERM";
  }
}

} // namespace

Stopped::Stopped(int s, const std::string& note, const std::string& kept)
    : std::runtime_error(std::string("stopped by ") + signal_name(s) + "; " + kept + note),
      signal(s), note(note) {}

void catch_stop_signals() {
  struct sigaction a {};
  a.sa_handler = record_stop;
  sigemptyset(&a.sa_mask);
  a.sa_flags = 0; // no SA_RESTART: a parent waiting for its child wakes up to pass it on
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT})
    sigaction(s, &a, nullptr);
}

int stop_signal() {
  return asked;
}

void stop_if_asked() {
  if (asked)
    throw Stopped(asked);
}

StopPassedOn::StopPassedOn(int pid) : slot_(-1) {
  for (int k = 0; k < max_children && slot_ < 0; ++k) {
    int free = 0;
    if (children[k].compare_exchange_strong(free, pid))
      slot_ = k;
  }
  // With no slot left (more children at once than slots), the stop reaches the child only when
  // it interrupts the thread waiting for it (run_program).
  if (asked) // came before the slot was taken
    ::kill(pid, asked);
}

bool StopPassedOn::by_the_handler() const {
  return slot_ >= 0;
}

StopPassedOn::~StopPassedOn() {
  if (slot_ >= 0)
    children[slot_].store(0);
}

} // namespace softimpact::coupling
