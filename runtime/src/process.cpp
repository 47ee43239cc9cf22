#include "qplan/runtime/process.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "qplan/errors.hpp"

namespace qplan::app {

int runProcess(const std::vector<std::string>& args, const std::string& output_path) {
  if (args.empty()) throw Error("runProcess: no command");
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child < 0) throw Error("cannot start " + args[0]);
  if (child == 0) {
    if (!output_path.empty()) {
      const int fd = open(output_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0) _exit(127);
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    execvp(argv[0], argv.data());
    std::fprintf(stderr, "qplan: cannot run %s\n", argv[0]);
    _exit(127);
  }
  int status = 0;
  if (waitpid(child, &status, 0) < 0) throw Error("waiting for " + args[0] + " failed");
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 1;
}

std::string systemPython() {
  if (const char* env = std::getenv("QPLAN_PYTHON")) return env;
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

}  // namespace qplan::app
