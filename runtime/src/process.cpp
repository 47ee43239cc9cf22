#include "qplan/runtime/process.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"

namespace qplan::runtime {

int runProcess(const std::vector<std::string>& args, const std::string& output_path,
               ProcessUsage* usage) {
  if (args.empty()) throw Error("runProcess: no command");
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The output is collected through a pipe and written atomically once the
  // child has exited: a full disk never leaves a cut log under its name.
  int pipe_fds[2] = {-1, -1};
  if (!output_path.empty() && pipe(pipe_fds) != 0) throw Error("cannot start " + args[0]);
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child < 0) throw Error("cannot start " + args[0]);
  if (child == 0) {
    if (!output_path.empty()) {
      dup2(pipe_fds[1], STDOUT_FILENO);
      dup2(pipe_fds[1], STDERR_FILENO);
      close(pipe_fds[0]);
      close(pipe_fds[1]);
    }
    execvp(argv[0], argv.data());
    std::fprintf(stderr, "qplan: cannot run %s\n", argv[0]);
    _exit(127);
  }
  std::string output;
  if (!output_path.empty()) {
    close(pipe_fds[1]);
    char buffer[1 << 14];
    for (;;) {
      const ssize_t n = read(pipe_fds[0], buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      output.append(buffer, static_cast<std::size_t>(n));
    }
    close(pipe_fds[0]);
  }
  int status = 0;
  rusage used{};
  while (wait4(child, &status, 0, &used) < 0)
    if (errno != EINTR) throw Error("waiting for " + args[0] + " failed");
  if (usage) {
    usage->max_rss_kb = used.ru_maxrss;
    usage->user_seconds = static_cast<double>(used.ru_utime.tv_sec) + 1e-6 * used.ru_utime.tv_usec;
    usage->system_seconds =
        static_cast<double>(used.ru_stime.tv_sec) + 1e-6 * used.ru_stime.tv_usec;
  }
  if (!output_path.empty()) writeFileAtomically(output_path, output);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 1;
}

std::string systemPython() {
  if (const char* env = std::getenv("QPLAN_PYTHON")) return env;
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

int runReportStep(const std::string& who, const std::string& python, const std::string& script,
                  const std::vector<std::string>& args, const std::string& consequence) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(script, ec)) {
    std::fprintf(stderr, "%s: the report script %s is not a file; %s\n", who.c_str(),
                 script.c_str(), consequence.c_str());
    return 1;
  }
  std::vector<std::string> command{python, script};
  command.insert(command.end(), args.begin(), args.end());
  const int rc = runProcess(command);
  if (rc == 0) return 0;
  const std::string how = rc == 127  ? "could not be started by " + python
                          : rc > 128 ? "was killed by signal " + std::to_string(rc - 128)
                                     : "exited with code " + std::to_string(rc);
  std::fprintf(stderr, "%s: the report script %s %s (its messages are above); %s\n", who.c_str(),
               script.c_str(), how.c_str(), consequence.c_str());
  return 1;
}

}  // namespace qplan::runtime
