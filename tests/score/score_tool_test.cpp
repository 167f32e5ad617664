// vireo-score as a process: an exception that escapes its main is one line and exit code 1,
// not std::terminate (issue 14).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include "io/dataset.h"

namespace vireo {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int code = -1;
  std::string output;  // stdout and stderr
};

Outcome run(const std::string& args) {
  Outcome r;
  FILE* p = popen((std::string(VIREO_SCORE_PATH) + " " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(ScoreTool, AnExceptionOutOfMainIsOneLineAndExitCodeOne) {
  std::random_device rd;
  const fs::path dir = fs::temp_directory_path() / ("vireo-score-tool-" + std::to_string(rd()));
  sensor::CameraInfo cam;
  cam.name = "cam_left";
  cam.width = 32;
  cam.height = 24;
  cam.rate_hz = 15;
  cam.intrinsics = {30, 30, 15.5, 11.5};
  cam.distortion_coefficients = {0, 0, 0, 0};
  auto w = io::DatasetWriter::create(dir / "data", {cam});
  ASSERT_TRUE(w.ok()) << w.error();
  sensor::TruthSample t;
  t.stamp_ns = 100;
  ASSERT_EQ((*w)->write(t), std::nullopt);
  ASSERT_EQ((*w)->close(), std::nullopt);
  // A path component longer than NAME_MAX: std::filesystem::exists() throws (ENAMETOOLONG).
  const fs::path estimates = dir / std::string(300, 'e');
  const Outcome r =
      run("--dataset " + (dir / "data").string() + " --estimates " + estimates.string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_EQ(r.output,
            "vireo-score: internal error: filesystem error: status: "
            "File name too long [" +
                (estimates / "attitude.csv").string() + "]\n");
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace
}  // namespace vireo
