#include "povray/pov_render.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "io/png.h"

extern char** environ;

namespace vireo::povray {

namespace {

std::optional<pid_t> spawn(const std::vector<std::string>& argv, const fs::path& cwd,
                           const fs::path& log_file) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, fs::absolute(log_file).c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return std::nullopt;
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string tail(const fs::path& file, std::size_t chars) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  return s.size() > chars ? s.substr(s.size() - chars) : s;
}

// Reads a file that may be gzip'ed (zlib reads plain files through the same call).
std::optional<std::vector<unsigned char>> read_maybe_gzip(const fs::path& file) {
  gzFile f = gzopen(file.c_str(), "rb");
  if (!f) return std::nullopt;
  std::vector<unsigned char> bytes;
  unsigned char buf[65536];
  int n = 0;
  while ((n = gzread(f, buf, sizeof buf)) > 0) bytes.insert(bytes.end(), buf, buf + n);
  gzclose(f);
  if (n < 0) return std::nullopt;
  return bytes;
}

}  // namespace

std::optional<int> run_process(const std::vector<std::string>& argv, const fs::path& cwd,
                               const fs::path& log_file) {
  const std::optional<pid_t> pid = spawn(argv, cwd, log_file);
  if (!pid) return std::nullopt;
  return wait_exit(*pid);
}

std::optional<fs::path> find_povray() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path p = fs::path(dir) / "povray";
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return std::nullopt;
}

std::optional<std::string> write_world_assets(const fs::path& photo_dir, const fs::path& dir,
                                              const WorldAssets& assets) {
  const std::pair<const char*, std::string> photos[] = {{"aero1.jpg", assets.aerial_large},
                                                        {"aero3.jpg", assets.aerial_small}};
  for (const auto& [source_name, target] : photos) {
    fs::path source = photo_dir / source_name;
    if (!fs::exists(source)) source += ".gz";
    const auto bytes = read_maybe_gzip(source);
    if (!bytes) {
      return (photo_dir / source_name).string() +
             "(.gz): cannot read (Debian package opencv-doc has it)";
    }
    const cv::Mat photo = cv::imdecode(*bytes, cv::IMREAD_COLOR);
    if (photo.cols < 640 || photo.rows < 360) {
      return source.string() + ": not a JPEG of at least 640 x 360";
    }
    const cv::Mat ground = photo(cv::Rect(0, photo.rows - 360, 640, 360));
    const std::string failed = io::write_png(dir / target, ground);
    if (!failed.empty()) return (dir / target).string() + ": " + failed;
  }
  return std::nullopt;
}

RenderResult render_animation(const std::string& scene, int frames, int width, int height,
                              const fs::path& work_dir, const std::string& name,
                              const RenderOptions& options) {
  RenderResult result;
  const fs::path scene_file = work_dir / (name + ".pov");
  {
    std::ofstream out(scene_file);
    out << scene;
    if (!out) {
      result.error = scene_file.string() + ": cannot write";
      return result;
    }
  }
  const std::optional<fs::path> povray = find_povray();
  if (!povray) {
    result.error = "povray not found in PATH (Debian package povray)";
    return result;
  }
  const int S = std::max(1, options.supersample);
  const int jobs = std::clamp(options.jobs, 1, std::max(1, frames));
  struct Job {
    pid_t pid;
    fs::path log;
  };
  std::vector<Job> running;
  for (int j = 0; j < jobs; ++j) {
    // Contiguous frame ranges: each process parses the scene once per frame it renders.
    const int first = frames * j / jobs, last = frames * (j + 1) / jobs - 1;
    if (last < first) continue;
    std::vector<std::string> argv = {povray->string(),
                                     "+I" + scene_file.filename().string(),
                                     "+O" + name + "_",
                                     "+W" + std::to_string(width * S),
                                     "+H" + std::to_string(height * S),
                                     "+KFI0",
                                     "+KFF" + std::to_string(frames - 1),
                                     "+SF" + std::to_string(first),
                                     "+EF" + std::to_string(last),
                                     "+FN8",
                                     "-D",
                                     "-V",
                                     "-GS",
                                     "+WT1",
                                     "+Q" + std::to_string(options.quality)};
    if (options.antialias_threshold > 0) {
      argv.push_back("+A" + std::to_string(options.antialias_threshold));
      argv.push_back("+AM2");
      argv.push_back("+R2");
    } else {
      argv.push_back("-A");
    }
    const fs::path log = work_dir / (name + "_" + std::to_string(j) + ".log");
    fs::remove(log);
    const std::optional<pid_t> pid = spawn(argv, work_dir, log);
    if (!pid) {
      result.error = povray->string() + ": cannot start";
      break;
    }
    running.push_back({*pid, log});
  }
  for (const Job& job : running) {
    const int rc = wait_exit(job.pid);
    if (rc != 0 && result.error.empty()) {
      result.error = "povray exited with " + std::to_string(rc) + "; " + job.log.string() +
                     " ends:\n" + tail(job.log, 1500);
    }
  }
  if (!result.error.empty()) return result;
  // POV-Ray names frame k "<name>_<k>.png", k zero-padded to the digits of the last frame.
  std::map<int, fs::path> by_frame;
  const std::string prefix = name + "_";
  for (const auto& entry : fs::directory_iterator(work_dir)) {
    const std::string f = entry.path().filename().string();
    if (f.rfind(prefix, 0) != 0 || entry.path().extension() != ".png") continue;
    const std::string digits = f.substr(prefix.size(), f.size() - prefix.size() - 4);
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    by_frame[std::stoi(digits)] = entry.path();
  }
  // A one-frame "animation" is a still: POV-Ray writes "<name>_.png".
  if (frames == 1 && fs::exists(work_dir / (prefix + ".png")))
    by_frame[0] = work_dir / (prefix + ".png");
  for (int k = 0; k < frames; ++k) {
    const auto it = by_frame.find(k);
    if (it == by_frame.end()) {
      result.error = "povray wrote no image for frame " + std::to_string(k) + " of " + name;
      result.files.clear();
      return result;
    }
    result.files.push_back(it->second);
  }
  return result;
}

cv::Mat load_frame(const fs::path& file, int supersample, std::string* error) {
  cv::Mat image = io::read_png(file, error);
  if (image.empty()) return image;
  if (image.channels() == 1) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
  const int S = std::max(1, supersample);
  if (S > 1) {
    // INTER_AREA at an integer factor is the exact mean of each S x S block.
    cv::Mat small;
    cv::resize(image, small, cv::Size(image.cols / S, image.rows / S), 0, 0, cv::INTER_AREA);
    image = small;
  }
  return image;
}

}  // namespace vireo::povray
