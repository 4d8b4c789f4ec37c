// Runs a simulation in a child process of its own and brings its result back through a pipe:
// SystemC elaborates once per process, so a test that compares several whole-board runs runs
// each in a child (this process never elaborates).  T must be trivially copyable.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <functional>
#include <type_traits>

namespace lensvp::test {

template <class T>
T in_child(const std::function<T()>& simulate) {
  static_assert(std::is_trivially_copyable_v<T>, "the result crosses a pipe as bytes");
  int fd[2];
  if (pipe(fd) != 0) ADD_FAILURE() << "pipe";
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    const T r = simulate();
    const ssize_t n = write(fd[1], &r, sizeof r);
    _exit(n == ssize_t(sizeof r) ? 0 : 1);
  }
  close(fd[1]);
  T r{};
  const ssize_t n = read(fd[0], &r, sizeof r);
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_EQ(n, ssize_t(sizeof r)) << "child simulation died";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  return r;
}

}  // namespace lensvp::test
