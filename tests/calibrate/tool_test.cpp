// vireo-calibrate as a process: files in, files and one-line messages out.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>
#include <opencv2/imgproc.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "calibrate/synthetic.h"
#include "io/dataset.h"
#include "io/png.h"
#include "io/test_support.h"

namespace vireo::calibrate {
namespace {

namespace fs = std::filesystem;

const Board kBoard{8, 6, 0.04};

struct Dir {
  fs::path path;
  Dir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("vireo-calibrate-test-" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~Dir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string operator/(const std::string& f) const { return (path / f).string(); }
};

struct Outcome {
  int code = -1;
  std::string output;  // stdout and stderr
};

Outcome run(const std::string& args) {
  Outcome r;
  FILE* p = popen((std::string(VIREO_CALIBRATE_PATH) + " " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string read(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `views` omni views of the simulator's camera (pose 2 is one the detector misses: use 12).
std::string omni_images(const Dir& d, int views) {
  const camera::OmniCamera cam = camera::paper_omni_camera(640, 480);
  const auto poses = test::omni_poses(kBoard);
  std::string args;
  for (int i = 0; i < views; ++i) {
    const std::string f = d / ("omni_" + std::to_string(i) + ".png");
    EXPECT_EQ(io::write_png(f, test::render_board(cam, kBoard, poses[i == 2 ? 12 : i], 10 + i)),
              "");
    args += " " + f;
  }
  return args;
}

TEST(CalibrateTool, OmniWritesTheSensorYamlAndNamesRejectedImages) {
  Dir d;
  std::string images = omni_images(d, 6);
  const std::string blank = d / "blank.png";
  ASSERT_EQ(io::write_png(blank, test::blank_image(640, 480)), "");
  const std::string out = d / "cam_omni/sensor.yaml";
  const Outcome r =
      run("omni --board 8x6 --square 0.04 --rate-hz 15 --T-BS 0,0,0.3 --no-distortion" + images +
          " " + blank + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("rejected " + blank + ": board 8x6 not found\n"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("omni: 6 of 7 images used"), std::string::npos) << r.output;
  auto parsed = io::parse_sensor_yaml(read(out), out);
  ASSERT_TRUE(parsed.ok()) << parsed.error();
  const camera::OmniCamera m = parsed->camera.omni();
  const camera::OmniCamera t = camera::paper_omni_camera(640, 480);
  EXPECT_NEAR(m.xi, t.xi, 0.02 * t.xi);
  EXPECT_NEAR(m.fu, t.fu, 0.01 * t.fu);
  EXPECT_NEAR(m.fv, t.fv, 0.01 * t.fu);  // negative: the simulator's convention
  EXPECT_NEAR(m.cu, t.cu, 1.0);
  EXPECT_NEAR(m.cv, t.cv, 1.0);
  EXPECT_EQ(parsed->camera.rate_hz, 15);
  EXPECT_EQ(parsed->camera.body_T_sensor.translation(), geometry::Vec3(0, 0, 0.3));

  // --no-mirror-reversed writes OpenCV's positive fv.
  const Outcome r2 = run("omni --board 8x6 --square 0.04 --no-mirror-reversed --no-distortion" +
                         images + " -o " + d / "opencv.yaml");
  ASSERT_EQ(r2.code, 0) << r2.output;
  EXPECT_NE(r2.output.find("note: no --rate-hz"), std::string::npos) << r2.output;
  const std::string text = read(d / "opencv.yaml");
  EXPECT_EQ(text.find("rate_hz"), std::string::npos);
  EXPECT_NE(text.find("camera_model: omni"), std::string::npos);
  const YAML::Node y = YAML::Load(text);
  EXPECT_NEAR(y["intrinsics"][2].as<double>(), -m.fv, 1e-9);
}

TEST(CalibrateTool, BadInputGivesOneClearLine) {
  Dir d;
  const std::string images = omni_images(d, 3);
  const std::string text = d / "notes.txt";
  std::ofstream(text) << "not an image\n";
  const std::string huge = d / "huge.png";  // a header claiming 10 GB of pixels (issue 14)
  io::test::write_png_claiming(huge, 100000, 100000);
  struct Case {
    std::string args, message;
    int code;
  };
  const Case cases[] = {
      {"omni --board 8-6 --square 0.04 " + text + " -o x.yaml",
       "vireo-calibrate: --board '8-6': expected COLSxROWS (inner corners), e.g. 9x6\n", 2},
      {"omni --board 8x6 --square 0.04 " + d / "missing.png" + " -o x.yaml",
       "vireo-calibrate: " + d / "missing.png" + ": no such file\n", 2},
      {"omni --board 8x6 --square 0.04 " + text + " -o x.yaml",
       "vireo-calibrate: " + text + ": not a PNG file (vireo-calibrate reads PNG only)\n", 2},
      {"omni --board 8x6 --square 0.04" + images + " -o " + d / "x.yaml",
       "vireo-calibrate: omni: 3 views with the board (" + d / "omni_0.png" + ", " +
           d / "omni_1.png" + ", " + d / "omni_2.png" + "), need at least 4\n",
       1},
      {"stereo --board 8x6 --square 0.04 --left a.png b.png --right c.png -o " + d / "s",
       "vireo-calibrate: --left has 2 images, --right 1: give them in pairs\n", 2},
      {"omni-mask " + huge + " -o " + d / "m.png",
       "vireo-calibrate: " + huge + ": cannot read (100000x100000 is larger than 64 Mpx)\n", 2},
      {"omni-mask " + text + " -o " + d / "m.png",
       "vireo-calibrate: " + text + ": not a PNG file (vireo-calibrate reads PNG only)\n", 2},
      {"omni-mask " + d / "omni_0.png" + " -o " + d / "m.png" + " --add-polygon 1,2,3",
       "vireo-calibrate: --add-polygon '1,2,3': expected x1,y1,x2,y2,x3,y3[,...] (pixels, at "
       "least 3 points)\n",
       2},
  };
  for (const Case& c : cases) {
    const Outcome r = run(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.output;
    EXPECT_EQ(r.output, c.message) << c.args;
  }
  const Outcome none = run("");
  EXPECT_EQ(none.code, 2);
  EXPECT_EQ(none.output, "vireo-calibrate: A subcommand is required (see --help)\n");
  const Outcome square = run("omni --board 8x6 a.png -o b.yaml");
  EXPECT_EQ(square.code, 2);
  EXPECT_EQ(square.output, "vireo-calibrate: --square is required (see --help)\n");
  EXPECT_TRUE(fs::exists(d / "x.yaml") == false);
}

TEST(CalibrateTool, OmniMaskWritesTheRing) {
  Dir d;
  // A bright textured ring on black, camera reflection at the centre: rim 200, centre 50 px.
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::circle(img, {322, 236}, 200, cv::Scalar(150, 160, 170), cv::FILLED, cv::LINE_AA);
  cv::circle(img, {322, 236}, 50, cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA);
  cv::Mat noise(img.size(), CV_8UC3);
  cv::randu(noise, 0, 40);
  img += noise;
  const std::string in = d / "omni.png", out = d / "mask.png";
  ASSERT_EQ(io::write_png(in, img), "");
  const Outcome r =
      run("omni-mask " + in + " -o " + out + " --add-polygon 322,236,700,200,700,272");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("rim:    centre (322."), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("radius 200."), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("radius 50."), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 polygons removed"), std::string::npos) << r.output;
  const cv::Mat m = io::read_png(out);
  ASSERT_EQ(m.type(), CV_8UC1);
  EXPECT_EQ(m.at<std::uint8_t>(236, 322 - 120), 255);  // ring
  EXPECT_EQ(m.at<std::uint8_t>(236, 322 + 120), 0);    // the polygon
  EXPECT_EQ(m.at<std::uint8_t>(236, 322), 0);          // centre
  EXPECT_EQ(m.at<std::uint8_t>(10, 10), 0);            // beyond the rim
}

TEST(CalibrateTool, StereoWritesBothFilesAndRejectsIncompletePairs) {
  Dir d;
  camera::PinholeCamera cam;  // the simulator's stereo camera: 320x240, 60 degrees
  cam.width = 320;
  cam.height = 240;
  cam.fu = cam.fv = 160 / std::tan(geometry::rad(30));
  cam.cu = 159.5;
  cam.cv = 119.5;
  geometry::Pose right_T_left = geometry::Pose::Identity();
  right_T_left.translation() = geometry::Vec3(-0.1, 0, 0);
  const auto poses = test::stereo_poses(kBoard);
  std::string left = " --left", right = " --right";
  for (int i = 0; i < 9; ++i) {
    const std::string n = std::to_string(i) + ".png";
    const std::string l = d / ("l" + n), r = d / ("r" + n);
    EXPECT_EQ(io::write_png(l, test::render_board(cam, kBoard, poses[i], 100 + i)), "");
    EXPECT_EQ(io::write_png(
                  r, i == 8 ? test::blank_image(320, 240)
                            : test::render_board(cam, kBoard, right_T_left * poses[i], 200 + i)),
              "");
    left += " " + l;
    right += " " + r;
  }
  const std::string out = d / "calib";
  const Outcome r =
      run("stereo --board 8x6 --square 0.04 --rate-hz 15" + left + right + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("rejected pair " + d / "l8.png" + " + " + d / "r8.png" +
                          ": board not in the right image\n"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("stereo: 8 of 9 pairs used"), std::string::npos) << r.output;
  auto pl = io::parse_sensor_yaml(read(out + "/cam_left/sensor.yaml"), "left");
  auto pr = io::parse_sensor_yaml(read(out + "/cam_right/sensor.yaml"), "right");
  ASSERT_TRUE(pl.ok()) << pl.error();
  ASSERT_TRUE(pr.ok()) << pr.error();
  EXPECT_EQ(pl->camera.model, sensor::CameraInfo::Model::pinhole);
  EXPECT_TRUE(pl->camera.body_T_sensor.isApprox(geometry::Pose::Identity()));
  const geometry::Vec3 b = pr->camera.body_T_sensor.translation();
  EXPECT_NEAR(b.x(), 0.1, 0.002);
  EXPECT_NEAR(b.y(), 0, 0.002);
  EXPECT_NEAR(pl->camera.pinhole().fu, cam.fu, 0.01 * cam.fu) << r.output;
}

}  // namespace
}  // namespace vireo::calibrate
