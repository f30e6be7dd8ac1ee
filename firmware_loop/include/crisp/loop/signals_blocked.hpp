#pragma once
// Blocks SIGINT and SIGTERM in the calling thread while it lives, so that the threads it
// starts meanwhile (the loop, log writer, bridges: they inherit the mask) never take them
// and the thread that owns the stop handling does.
#include <pthread.h>
#include <signal.h>

namespace crisp::loop {

class SignalsBlocked {
 public:
  SignalsBlocked() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  ~SignalsBlocked() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  SignalsBlocked(const SignalsBlocked&) = delete;
  SignalsBlocked& operator=(const SignalsBlocked&) = delete;

 private:
  sigset_t previous_;
};

}  // namespace crisp::loop
