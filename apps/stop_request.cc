#include "apps/stop_request.h"

#include <csignal>
#include <cstring>
#include <string>

namespace softimpact::app {

namespace {

volatile std::sig_atomic_t asked = 0;

extern "C" void record_stop(int signal) {
  asked = signal;
}

} // namespace

Stopped::Stopped(int s, const std::string& note)
    : std::runtime_error(std::string("stopped by ") + (s == SIGINT ? "SIGINT" : "SIGTERM") +
                         "; the output directory keeps its previous result" + note),
      signal(s) {}

void catch_stop_signals() {
  struct sigaction a {};
  a.sa_handler = record_stop;
  sigemptyset(&a.sa_mask);
  a.sa_flags = 0; // no SA_RESTART: a parent waiting for its child wakes up to pass it on
  sigaction(SIGINT, &a, nullptr);
  sigaction(SIGTERM, &a, nullptr);
}

int stop_signal() {
  return asked;
}

void stop_if_asked() {
  if (asked)
    throw Stopped(asked);
}

} // namespace softimpact::app
