#pragma once
// Runs work in a child process, so that a crash or a hang of a plugin is
// reported instead of ending the caller: `qplan check-plugin` runs each check
// this way (docs/plugins.md, "Checking a plugin").
#include <functional>
#include <string>
#include <vector>

namespace qplan::check {

/// How a child process ended.
struct ChildOutcome {
  enum class End {
    Reported,  // exited 0 after writing its report
    Crashed,   // killed by `signal`
    Exited,    // exited with `exit_code` (not 0, or without a report)
    TimedOut,  // still running after the timeout: killed (SIGKILL)
  };
  End end = End::Reported;
  std::string report;  // what the child wrote to its report descriptor
  int signal = 0;
  int exit_code = 0;
};

/// "SIGSEGV" for SIGSEGV, "signal 64" for a signal without a name.
std::string signalName(int signal);

/// Forks; the child runs `body` and writes what it returns as its report,
/// then ends with _exit(0): no atexit handlers, no static destructors. The
/// child shares stdout and stderr. stdout is flushed before the fork and
/// unbuffered in the child, so that what the child prints comes out whole,
/// before anything the caller prints after this returns, even when the
/// child crashes. An exception escaping `body` ends the child with exit code
/// 1. `timeout_seconds` > 0: a child still running after that long is
/// killed. The caller must have no other threads running.
ChildOutcome runInChild(const std::function<std::string()>& body, double timeout_seconds);

/// Forks and executes `argv` (argv[0] the program's path) with its report
/// descriptor as `report_fd`, which the program writes its report to; the
/// rest as runInChild. A program that cannot be executed exits with 127.
ChildOutcome runProgram(const std::vector<std::string>& argv, int report_fd,
                        double timeout_seconds);

/// Writes all of `bytes` to descriptor `fd` (a report); false on an error.
bool writeAll(int fd, const std::string& bytes);

}  // namespace qplan::check
