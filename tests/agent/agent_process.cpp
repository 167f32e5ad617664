#include "agent/agent_process.h"

#include <fcntl.h>
#include <linux/capability.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <stdexcept>

namespace vireo::testing {

std::string agent_path() {
  return VIREO_AGENT_PATH;
}

namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
}

}  // namespace

AgentProcess::AgentProcess(const std::vector<std::string>& args, SpawnOptions options) {
  // Everything the child needs is prepared before fork: after it only async-signal-safe calls.
  const std::string path = agent_path();
  std::vector<std::string> argv_storage{path};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);

  int out[2];
  int err[2];
  if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0) fail("pipe2");
  pid_ = ::fork();
  if (pid_ < 0) fail("fork");
  if (pid_ == 0) {
    ::dup2(out[1], STDOUT_FILENO);
    ::dup2(err[1], STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    ::close_range(3, ~0U, 0);  // the test's sockets and pipes stay with the test
    if (options.umask) ::umask(static_cast<mode_t>(*options.umask));
    if (options.file_size_limit_bytes) {
      const rlimit limit{*options.file_size_limit_bytes, *options.file_size_limit_bytes};
      if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(126);
    }
    if (options.drop_file_capabilities && ::geteuid() == 0) {
      if (::prctl(PR_CAPBSET_DROP, CAP_DAC_OVERRIDE, 0, 0, 0) != 0 ||
          ::prctl(PR_CAPBSET_DROP, CAP_DAC_READ_SEARCH, 0, 0, 0) != 0) {
        static const char msg[] = "spawn: cannot drop CAP_DAC_OVERRIDE\n";
        (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
        ::_exit(126);
      }
    }
    ::execv(argv[0], argv.data());
    static const char msg[] = "spawn: exec failed\n";
    (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(out[1]);
  ::close(err[1]);
  reader_ = std::thread([this, o = out[0], e = err[0]] { read_output(o, e); });
}

AgentProcess::~AgentProcess() {
  if (!exit_code_ && pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  if (reader_.joinable()) reader_.join();
}

void AgentProcess::read_output(int out_fd, int err_fd) {
  pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
  int open_fds = 2;
  char buffer[4096];
  while (open_fds > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[i].fd, buffer, sizeof buffer);
      if (n > 0) {
        std::lock_guard lock(mutex_);
        (i == 0 ? stdout_ : stderr_).append(buffer, static_cast<std::size_t>(n));
        changed_.notify_all();
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  std::lock_guard lock(mutex_);
  output_closed_ = true;
  changed_.notify_all();
}

std::optional<std::string> AgentProcess::wait_for_stderr(const std::string& needle,
                                                         std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  std::optional<std::string> found;
  changed_.wait_for(lock, timeout, [&] {
    for (const std::string& line : lines_of(stderr_)) {
      if (line.find(needle) != std::string::npos) {
        found = line;
        return true;
      }
    }
    return output_closed_;
  });
  return found;
}

std::uint16_t AgentProcess::wait_for_port(std::chrono::milliseconds timeout) {
  const auto line = wait_for_stderr("listening on ", timeout);
  if (!line) return 0;
  // "listening on HOST:PORT, vehicle ..."
  const std::size_t begin = line->find("listening on ");
  const std::size_t comma = line->find(',', begin);
  const std::size_t colon = line->rfind(':', comma);
  if (comma == std::string::npos || colon == std::string::npos || colon < begin) return 0;
  const auto port = number_after(line->substr(0, comma), line->substr(begin, colon + 1 - begin));
  return port && *port <= 65535 ? static_cast<std::uint16_t>(*port) : 0;
}

void AgentProcess::send_signal(int signal) {
  if (!exit_code_ && pid_ > 0) ::kill(pid_, signal);
}

std::optional<int> AgentProcess::wait_exit(std::chrono::milliseconds timeout) {
  if (exit_code_) return exit_code_;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      if (reader_.joinable()) reader_.join();  // the pipes close with the process
      return exit_code_;
    }
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

std::string AgentProcess::stderr_text() const {
  std::lock_guard lock(mutex_);
  return stderr_;
}

std::string AgentProcess::stdout_text() const {
  std::lock_guard lock(mutex_);
  return stdout_;
}

RunResult run_agent(const std::vector<std::string>& args, std::chrono::milliseconds timeout,
                    SpawnOptions options) {
  const auto start = std::chrono::steady_clock::now();
  AgentProcess agent(args, options);
  RunResult r;
  r.exit_code = agent.wait_exit(timeout);
  r.elapsed = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::steady_clock::now() - start);
  if (!r.exit_code) {
    agent.send_signal(SIGKILL);
    agent.wait_exit(std::chrono::seconds(5));
  }
  r.out = agent.stdout_text();
  r.err = agent.stderr_text();
  return r;
}

TempDir::TempDir() {
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    auto p = std::filesystem::temp_directory_path() / ("vireo-test-" + std::to_string(rd()));
    if (std::filesystem::create_directory(p)) {
      path_ = p;
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary directory");
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

void write_file(const std::filesystem::path& file, const std::string& text, unsigned mode) {
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << text;
  }
  if (::chmod(file.c_str(), static_cast<mode_t>(mode)) != 0) fail("chmod " + file.string());
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) {
      out.push_back(text.substr(begin));
      break;
    }
    out.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return out;
}

std::optional<std::uint64_t> number_after(const std::string& line, const std::string& label) {
  const std::size_t at = line.find(label);
  if (at == std::string::npos) return std::nullopt;
  const char* begin = line.data() + at + label.size();
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(begin, line.data() + line.size(), value);
  if (ec != std::errc{}) return std::nullopt;
  return value;
}

std::uint64_t resident_bytes(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      std::uint64_t kib = 0;
      status >> kib;
      return kib * 1024;
    }
    std::getline(status, key);
  }
  return 0;
}

}  // namespace vireo::testing
