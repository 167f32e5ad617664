#include "support/mcap_core.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

extern char** environ;

namespace vireo::test_support {

McapCoreRun RunMcapCore(const std::filesystem::path& file) {
  McapCoreRun run;
  std::string node = VIREO_NODE;
  if (node.empty()) {
    run.output =
        "node was not found when CMake configured the build: install Node.js and npm "
        "(./vireo setup), then reconfigure";
    return run;
  }
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) {
    run.output = std::string("pipe: ") + std::strerror(errno);
    return run;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  std::string script = VIREO_MCAP_CHECK;
  std::string path = file.string();
  std::vector<char*> args{node.data(), script.data(), path.data(), nullptr};
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, node.c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[1]);
  if (rc != 0) {
    ::close(pipe_fds[0]);
    run.output = node + ": cannot run: " + std::strerror(rc);
    return run;
  }
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(pipe_fds[0], buffer, sizeof buffer);
    if (n > 0) {
      run.output.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(pipe_fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

::testing::AssertionResult McapCoreAccepts(const std::filesystem::path& file) {
  const McapCoreRun run = RunMcapCore(file);
  if (run.exit_code == 0) return ::testing::AssertionSuccess() << run.output;
  auto failure = ::testing::AssertionFailure();
  if (run.exit_code == 2) {
    failure << "the @mcap/core check cannot run (run ./vireo setup; it installs the test-only npm "
               "packages into tests/mcap_js/node_modules):\n";
  } else {
    failure << "@mcap/core rejects " << file << " (exit " << run.exit_code << "):\n";
  }
  return failure << run.output;
}

}  // namespace vireo::test_support
