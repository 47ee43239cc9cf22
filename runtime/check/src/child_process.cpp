#include "qplan/check/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <thread>

namespace qplan::check {

std::string signalName(int signal) {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 32))
  if (const char* abbreviation = sigabbrev_np(signal)) return std::string("SIG") + abbreviation;
#endif
  return "signal " + std::to_string(signal);
}

bool writeAll(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

namespace {

using Clock = std::chrono::steady_clock;

/// A pipe whose descriptors are closed on exec and at the end of the scope.
struct Pipe {
  int read = -1, write = -1;
  Pipe() {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0)
      throw std::runtime_error(std::string("pipe2: ") + std::strerror(errno));
    read = fds[0];
    write = fds[1];
  }
  ~Pipe() {
    closeRead();
    closeWrite();
  }
  Pipe(const Pipe&) = delete;
  Pipe& operator=(const Pipe&) = delete;
  void closeRead() {
    if (read >= 0) ::close(read);
    read = -1;
  }
  void closeWrite() {
    if (write >= 0) ::close(write);
    write = -1;
  }
};

/// In the child: stdout unbuffered, so nothing it prints is lost in a crash.
void prepareChildStdout() {
  std::setvbuf(stdout, nullptr, _IONBF, 0);
  std::cout.setf(std::ios::unitbuf);
}

/// Reads the child's report until it closes the pipe, waits for it and says
/// how it ended; kills it once `timeout_seconds` (> 0) have passed.
ChildOutcome collect(pid_t pid, Pipe& pipe, double timeout_seconds) {
  pipe.closeWrite();
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(timeout_seconds > 0 ? timeout_seconds : 0));
  const auto remainingMs = [&]() -> int {
    if (timeout_seconds <= 0) return -1;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    return left > 0 ? static_cast<int>(std::min<long long>(left, 60000)) : 0;
  };
  ChildOutcome outcome;
  bool timed_out = false;
  char buffer[4096];
  while (pipe.read >= 0) {
    pollfd p{pipe.read, POLLIN, 0};
    const int wait_ms = remainingMs();
    const int ready = ::poll(&p, 1, wait_ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0 && wait_ms == 0) {
      timed_out = true;
      break;
    }
    if (ready <= 0) continue;
    const ssize_t n = ::read(pipe.read, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // end of file: the child closed it or ended
    outcome.report.append(buffer, static_cast<std::size_t>(n));
  }
  pipe.closeRead();
  // The report is complete; the child may still be on its way out.
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  for (;;) {
    const bool blocking = timed_out || timeout_seconds <= 0;
    const pid_t done = ::waitpid(pid, &status, blocking ? 0 : WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR)
      throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    if (done == 0 && remainingMs() == 0) {
      timed_out = true;
      ::kill(pid, SIGKILL);
    } else if (done == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  if (timed_out) {
    outcome.end = ChildOutcome::End::TimedOut;
    return outcome;
  }
  if (WIFSIGNALED(status)) {
    outcome.end = ChildOutcome::End::Crashed;
    outcome.signal = WTERMSIG(status);
  } else {
    outcome.exit_code = WEXITSTATUS(status);
    outcome.end = outcome.exit_code == 0 ? ChildOutcome::End::Reported : ChildOutcome::End::Exited;
  }
  return outcome;
}

pid_t forkFlushed() {
  std::cout.flush();
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  return pid;
}

}  // namespace

ChildOutcome runInChild(const std::function<std::string()>& body, double timeout_seconds) {
  Pipe pipe;
  const pid_t pid = forkFlushed();
  if (pid == 0) {
    pipe.closeRead();
    prepareChildStdout();
    int code = 0;
    try {
      if (!writeAll(pipe.write, body())) code = 1;
    } catch (...) {
      code = 1;
    }
    std::fflush(stdout);
    ::_exit(code);
  }
  return collect(pid, pipe, timeout_seconds);
}

ChildOutcome runProgram(const std::vector<std::string>& argv, int report_fd,
                        double timeout_seconds) {
  if (argv.empty()) throw std::invalid_argument("runProgram: no program");
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  Pipe pipe;
  const pid_t pid = forkFlushed();
  if (pid == 0) {
    // dup2 clears close-on-exec on the copy; a pipe already at report_fd keeps it.
    if (pipe.write == report_fd) {
      ::fcntl(report_fd, F_SETFD, 0);
    } else if (::dup2(pipe.write, report_fd) < 0) {
      ::_exit(127);
    }
    ::execv(args[0], args.data());
    std::fprintf(stderr, "qplan: cannot execute %s: %s\n", args[0], std::strerror(errno));
    ::_exit(127);
  }
  return collect(pid, pipe, timeout_seconds);
}

}  // namespace qplan::check
