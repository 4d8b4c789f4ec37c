// A host worker thread beside the simulation thread (decoding input ahead, checksumming frames
// behind): it starts with every signal blocked, so SIGINT / SIGTERM stay with the simulation
// thread, whose handler stops the run at a frame boundary; and it carries a name, as top and
// perf show it.  Host plumbing only: nothing modelled runs on it.
#pragma once

#include <csignal>
#include <pthread.h>
#include <thread>
#include <utility>

namespace lensvp::models {

template <class Body>
std::thread start_worker_thread(const char* name, Body&& body) {
  sigset_t all, before;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &before);  // (the new thread inherits the mask)
  std::thread worker;
  try {
    worker = std::thread(std::forward<Body>(body));
  } catch (...) {
    pthread_sigmask(SIG_SETMASK, &before, nullptr);
    throw;
  }
  pthread_sigmask(SIG_SETMASK, &before, nullptr);
  pthread_setname_np(worker.native_handle(), name);
  return worker;
}

}  // namespace lensvp::models
