/// @file
/// The real vireo-agent as a child process: started with fork/exec, its stdout and stderr
/// captured, killed (SIGKILL) and reaped in the destructor whatever the test did.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace vireo::testing {

/// Path of the vireo-agent binary built with the tests.
std::string agent_path();

struct SpawnOptions {
  /// Mode creation mask for the child; nullopt keeps the test's.
  std::optional<unsigned> umask;
  /// Root only: start the child without CAP_DAC_OVERRIDE and CAP_DAC_READ_SEARCH, so file
  /// permissions apply to it as to any user (to test an unreadable key file when tests run as
  /// root).
  bool drop_file_capabilities = false;
  /// RLIMIT_FSIZE for the child, in bytes (a full disk, without a disk to fill).
  std::optional<std::uint64_t> file_size_limit_bytes;
};

/// Not thread-safe except where noted; one test thread drives it.
class AgentProcess {
 public:
  explicit AgentProcess(const std::vector<std::string>& args, SpawnOptions options = {});
  ~AgentProcess();
  AgentProcess(const AgentProcess&) = delete;
  AgentProcess& operator=(const AgentProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// Waits until a stderr line contains `needle`; returns that line.
  std::optional<std::string> wait_for_stderr(const std::string& needle,
                                             std::chrono::milliseconds timeout);
  /// The UDP port from the agent's "listening on HOST:PORT" line; 0 if it never said so.
  std::uint16_t wait_for_port(std::chrono::milliseconds timeout = std::chrono::seconds(5));
  void send_signal(int signal);
  /// Exit code (or 128 + signal number when killed) once the process ended; nullopt on timeout.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout);
  /// Everything captured so far (thread-safe).
  std::string stderr_text() const;
  std::string stdout_text() const;

 private:
  void read_output(int out_fd, int err_fd);

  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::string stdout_, stderr_;
  bool output_closed_ = false;
  std::thread reader_;
};

/// Runs the agent to completion (killed after `timeout`).
struct RunResult {
  std::optional<int> exit_code;  ///< nullopt: it did not exit within the timeout
  std::string out;
  std::string err;
  std::chrono::milliseconds elapsed{0};
};
RunResult run_agent(const std::vector<std::string>& args,
                    std::chrono::milliseconds timeout = std::chrono::seconds(5),
                    SpawnOptions options = {});

/// A fresh directory under the system temp directory, removed with everything in it.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// Writes `text` to `file` and sets its mode.
void write_file(const std::filesystem::path& file, const std::string& text, unsigned mode);

/// Lines of `text` (without their newlines).
std::vector<std::string> lines_of(const std::string& text);

/// The number right after the first `label` in `line` ("received 12" -> 12), if there is one.
std::optional<std::uint64_t> number_after(const std::string& line, const std::string& label);

/// Resident memory of a process from /proc/PID/status (VmRSS), in bytes; 0 if unreadable.
std::uint64_t resident_bytes(pid_t pid);

}  // namespace vireo::testing
