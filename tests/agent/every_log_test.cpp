// Issue 17: the logs the agent writes by default, the dated files in the log folder, pass both
// the independent reader (@mcap/core) and the project's own `vireo-log check`: a short simulated
// flight and a link-only run (--source none), with $VIREO_LOG_DIR pointed at a fresh folder.
#include <gtest/gtest.h>

#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "agent/agent_process.h"
#include "support/mcap_core.h"

namespace vireo::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// $VIREO_LOG_DIR for the agents this test starts (they inherit the environment), restored after.
class ScopedLogDir {
 public:
  explicit ScopedLogDir(const fs::path& dir) {
    if (const char* old = ::getenv("VIREO_LOG_DIR")) old_ = old;
    ::setenv("VIREO_LOG_DIR", dir.c_str(), 1);
  }
  ~ScopedLogDir() {
    if (old_) {
      ::setenv("VIREO_LOG_DIR", old_->c_str(), 1);
    } else {
      ::unsetenv("VIREO_LOG_DIR");
    }
  }

 private:
  std::optional<std::string> old_;
};

struct Checked {
  int exit_code = -1;
  std::string output;
};

// `vireo-log check FILE`: its exit code and what it printed.
Checked vireo_log_check(const fs::path& file) {
  const std::string command =
      "'" + std::string(VIREO_LOG_PATH) + "' check '" + file.string() + "' 2>&1";
  Checked c;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return c;
  char buffer[4096];
  while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe))
    c.output.append(buffer, n);
  const int status = ::pclose(pipe);
  c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return c;
}

TEST(EveryLog, TheDatedLogsOfASimFlightAndALinkOnlyRunPassBothReaders) {
  TempDir dir;
  const fs::path logs = dir / "logs";
  {
    ScopedLogDir scoped(logs);
    const auto sim =
        run_agent({"--source", "sim", "--scenario", "manual", "--no-link", "--duration", "2"}, 60s);
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    EXPECT_NE(sim.err.find("flight log: " + logs.string() + "/"), std::string::npos) << sim.err;
    const auto none = run_agent({"--no-link", "--duration", "1.5"}, 30s);
    ASSERT_EQ(none.exit_code, 0) << none.err;
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(logs)) {
    if (entry.path().extension() == ".mcap") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 2u);
  auto ends_with = [](const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
  };
  EXPECT_EQ(std::count_if(files.begin(), files.end(),
                          [&](const fs::path& f) {
                            return ends_with(f.filename().string(), "Z_agent_sim-manual.mcap");
                          }),
            1);
  EXPECT_EQ(std::count_if(files.begin(), files.end(),
                          [&](const fs::path& f) {
                            return ends_with(f.filename().string(), "Z_agent_none.mcap");
                          }),
            1);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    EXPECT_TRUE(test_support::McapCoreAccepts(file));
    const Checked c = vireo_log_check(file);
    std::printf("%s", c.output.c_str());
    EXPECT_EQ(c.exit_code, 0) << c.output;
  }
}

}  // namespace
}  // namespace vireo::testing
