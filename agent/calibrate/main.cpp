// vireo-calibrate: omni and stereo checkerboard calibration, and the omni camera's mask, written
// as the Kalibr-style sensor.yaml / mask.png files Vireo reads (docs/calibration.md).
// Images are read as PNG only (through io's libpng reader, not OpenCV's imgcodecs).
#include <CLI/CLI.hpp>

#include <opencv2/core.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "calibrate/board.h"
#include "calibrate/mask.h"
#include "calibrate/omni.h"
#include "calibrate/sensor.h"
#include "calibrate/stereo.h"
#include "io/png.h"
#include "tools/guarded_main.h"

namespace {

using namespace vireo;
namespace fs = std::filesystem;

constexpr const char* kTool = "vireo-calibrate";

int fail(const std::string& why, int code = 2) {
  std::fprintf(stderr, "%s: %s\n", kTool, why.c_str());
  return code;
}

// The image, or the reason it cannot be used (one line, naming the file).
base::Result<cv::Mat, std::string> load(const std::string& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return file + ": no such file";
  std::ifstream in(file, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  if (!in || std::string(sig, 8) != "\x89PNG\r\n\x1a\n") {
    return file + ": not a PNG file (vireo-calibrate reads PNG only)";
  }
  std::string why;
  cv::Mat m = io::read_png(file, &why);
  if (m.empty()) return file + ": cannot read (" + why + ")";
  return m;
}

bool write_text(const fs::path& file, const std::string& text) {
  std::error_code ec;
  if (file.has_parent_path()) fs::create_directories(file.parent_path(), ec);
  std::ofstream out(file, std::ios::binary);
  out << text;
  return static_cast<bool>(out);
}

struct Common {
  std::string board_spec;
  double square_m = 0;
  double rate_hz = 0;
  std::string body_T_sensor;
  bool estimate_distortion = true;
  std::string refine = "subpix";  ///< subpix | detector | auto (calibrate/board.h)
};

// The corner sets to calibrate with, as --refine asks: both for auto (the lower RMS is kept).
base::Result<std::vector<calibrate::Refinement>, std::string> refinements(
    const std::string& refine) {
  using R = calibrate::Refinement;
  if (refine == "auto") return std::vector<R>{R::detector, R::subpix};
  if (refine == "detector") return std::vector<R>{R::detector};
  if (refine == "subpix") return std::vector<R>{R::subpix};
  return "--refine '" + refine + "': expected auto, detector or subpix";
}

const char* refinement_name(calibrate::Refinement r) {
  return r == calibrate::Refinement::detector ? "detector's corners" : "cornerSubPix";
}

void add_common(CLI::App* cmd, Common& c) {
  cmd->add_option("--board", c.board_spec, "inner corners COLSxROWS, e.g. 9x6")->required();
  cmd->add_option("--square", c.square_m, "side of a square, metres")->required();
  cmd->add_option("--rate-hz", c.rate_hz, "frame rate written to sensor.yaml (rate_hz)");
  cmd->add_option("--T-BS", c.body_T_sensor,
                  "body_T_sensor: 16 numbers (4x4 row-major) or x,y,z metres (default identity)");
  cmd->add_flag("!--no-distortion", c.estimate_distortion,
                "fix k1 = k2 = p1 = p2 = 0 instead of estimating them");
  cmd->add_option("--refine", c.refine,
                  "corners: subpix (default: the detector's, then cornerSubPix), detector (as "
                  "findChessboardCornersSB gives them) or auto (calibrate with both, keep the "
                  "lower RMS; docs/calibration.md)");
}

// Finds the board in each file; names every image where it is not found.
struct Detected {
  std::vector<calibrate::View> views;   ///< the detector's corners; empty where not found
  std::vector<calibrate::View> subpix;  ///< the same refined by cornerSubPix
  cv::Size size;

  const std::vector<calibrate::View>& of(calibrate::Refinement r) const {
    return r == calibrate::Refinement::detector ? views : subpix;
  }
};

base::Result<Detected, std::string> detect(const std::vector<std::string>& files,
                                           const calibrate::Board& board, bool report) {
  Detected d;
  for (const std::string& f : files) {
    auto img = load(f);
    if (!img) return img.error();
    if (d.size.width == 0) d.size = img->size();
    if (img->size() != d.size) {
      return f + ": " + std::to_string(img->cols) + "x" + std::to_string(img->rows) +
             ", the other images are " + std::to_string(d.size.width) + "x" +
             std::to_string(d.size.height);
    }
    auto corners = calibrate::find_board(*img, board, calibrate::Refinement::detector);
    if (!corners) {
      if (report) std::printf("rejected %s: %s\n", f.c_str(), corners.error().c_str());
      d.views.push_back({f, {}});
      d.subpix.push_back({f, {}});
    } else {
      d.views.push_back({f, *corners});
      d.subpix.push_back({f, calibrate::refine_corners(*img, board, *corners)});
    }
  }
  return d;
}

/// --rate and --T-BS into the sensor.yaml extras; "" or why --T-BS does not parse.
std::string read_extras(const Common& c, calibrate::SensorExtras& extras) {
  extras.rate_hz = c.rate_hz;
  if (c.body_T_sensor.empty()) return {};
  auto T = calibrate::parse_pose(c.body_T_sensor, "--T-BS");
  if (!T) return T.error();
  extras.body_T_sensor = *T;
  return {};
}

int run_omni(const Common& c, const std::vector<std::string>& images, const std::string& output,
             bool mirror_reversed) {
  auto board = calibrate::parse_board(c.board_spec, c.square_m);
  if (!board) return fail(board.error());
  calibrate::SensorExtras extras;
  if (const std::string why = read_extras(c, extras); !why.empty()) return fail(why);
  auto which = refinements(c.refine);
  if (!which) return fail(which.error());
  auto det = detect(images, *board, true);
  if (!det) return fail(det.error());
  calibrate::OmniOptions o;
  o.mirror_reversed = mirror_reversed;
  o.estimate_distortion = c.estimate_distortion;
  std::optional<calibrate::OmniCalibration> cal;
  calibrate::Refinement kept = which->front();
  for (const calibrate::Refinement r : *which) {
    std::vector<calibrate::View> good;
    for (const auto& v : det->of(r)) {
      if (!v.corners.empty()) good.push_back(v);
    }
    auto attempt = calibrate::calibrate_omni(good, *board, det->size, o);
    if (!attempt) return fail(attempt.error(), 1);
    if (which->size() > 1) {
      std::printf("  with the %s: RMS %.4f px\n", refinement_name(r), attempt->rms_px);
    }
    if (!cal || attempt->rms_px < cal->rms_px) {
      cal = std::move(*attempt);
      kept = r;
    }
  }
  for (const std::string& r : cal->rejected) std::printf("rejected %s\n", r.c_str());
  const camera::OmniCamera& m = cal->camera;
  std::printf("omni: %zu of %zu images used, RMS reprojection error %.4f px (%s)\n",
              cal->used.size(), images.size(), cal->rms_px, refinement_name(kept));
  std::printf("  xi %.6f  fu %.4f  fv %.4f  cu %.4f  cv %.4f  (%s)\n", m.xi, m.fu, m.fv, m.cu, m.cv,
              mirror_reversed ? "mirror-reversed: fv < 0, Vireo's right-handed frame"
                              : "as cv::omnidir: fv > 0");
  std::printf("  k1 %.6g  k2 %.6g  p1 %.6g  p2 %.6g\n", m.k1, m.k2, m.p1, m.p2);
  extras.comment = "vireo-calibrate omni: " + std::to_string(cal->used.size()) + " images, RMS " +
                   std::to_string(cal->rms_px) + " px, " + refinement_name(kept);
  const std::string text = calibrate::sensor_yaml_text(calibrate::omni_camera_info(m, extras));
  if (!write_text(output, text)) return fail(output + ": cannot write");
  if (c.rate_hz <= 0) {
    std::fprintf(stderr, "%s: note: no --rate-hz: %s has no rate_hz (Vireo's reader needs it)\n",
                 kTool, output.c_str());
  }
  std::printf("wrote %s\n", output.c_str());
  return 0;
}

int run_mask(const std::string& image, const std::string& output,
             const std::vector<std::string>& polygons, double margin_px) {
  std::vector<calibrate::Polygon> remove;
  for (const std::string& p : polygons) {
    auto poly = calibrate::parse_polygon(p);
    if (!poly) return fail(poly.error());
    remove.push_back(*poly);
  }
  auto img = load(image);
  if (!img) return fail(img.error());
  auto circles = calibrate::find_mirror_circles(*img);
  if (!circles) return fail(image + ": " + circles.error(), 1);
  const calibrate::Circle& r = circles->rim;
  std::printf("rim:    centre (%.2f, %.2f) radius %.2f px (%d edge points, residual %.2f px)\n",
              r.cu, r.cv, r.radius_px, r.points, r.residual_px);
  if (circles->centre) {
    const calibrate::Circle& c = *circles->centre;
    std::printf("centre: centre (%.2f, %.2f) radius %.2f px (%d edge points, residual %.2f px)\n",
                c.cu, c.cv, c.radius_px, c.points, c.residual_px);
  } else {
    std::printf("centre: no dark centre disc found (kept in the mask)\n");
  }
  const cv::Mat mask = calibrate::make_mask(img->size(), *circles, remove, margin_px);
  const std::string why = io::write_png(output, mask);
  if (!why.empty()) return fail(output + ": " + why);
  std::printf("wrote %s (%d of %d pixels usable, %zu polygons removed)\n", output.c_str(),
              cv::countNonZero(mask), static_cast<int>(mask.total()), remove.size());
  return 0;
}

int run_stereo(const Common& c, const std::vector<std::string>& left,
               const std::vector<std::string>& right, const std::string& dir) {
  auto board = calibrate::parse_board(c.board_spec, c.square_m);
  if (!board) return fail(board.error());
  if (left.size() != right.size()) {
    return fail("--left has " + std::to_string(left.size()) + " images, --right " +
                std::to_string(right.size()) + ": give them in pairs");
  }
  calibrate::SensorExtras extras;
  if (const std::string why = read_extras(c, extras); !why.empty()) return fail(why);
  auto which = refinements(c.refine);
  if (!which) return fail(which.error());
  auto l = detect(left, *board, true);
  if (!l) return fail(l.error());
  auto r = detect(right, *board, true);
  if (!r) return fail(r.error());
  if (l->size != r->size) return fail("the left and right images differ in size");
  for (std::size_t i = 0; i < left.size(); ++i) {
    const calibrate::View& a = l->views[i];
    const calibrate::View& b = r->views[i];
    if (a.corners.empty() || b.corners.empty()) {
      std::printf("rejected pair %s + %s: board not in %s\n", a.name.c_str(), b.name.c_str(),
                  a.corners.empty() && b.corners.empty() ? "either image"
                  : a.corners.empty()                    ? "the left image"
                                                         : "the right image");
    }
  }
  calibrate::StereoOptions o;
  o.estimate_distortion = c.estimate_distortion;
  std::optional<calibrate::StereoCalibration> cal;
  calibrate::Refinement kept = which->front();
  for (const calibrate::Refinement k : *which) {
    std::vector<calibrate::StereoView> pairs;
    for (std::size_t i = 0; i < left.size(); ++i) {
      const calibrate::View& a = l->of(k)[i];
      const calibrate::View& b = r->of(k)[i];
      if (!a.corners.empty() && !b.corners.empty()) pairs.push_back({a, b});
    }
    auto attempt = calibrate::calibrate_stereo(pairs, *board, l->size, o);
    if (!attempt) return fail(attempt.error(), 1);
    if (which->size() > 1) {
      std::printf("  with the %s: RMS %.4f px\n", refinement_name(k), attempt->rms_px);
    }
    if (!cal || attempt->rms_px < cal->rms_px) {
      cal = std::move(*attempt);
      kept = k;
    }
  }
  std::printf(
      "stereo: %zu of %zu pairs used, RMS reprojection error %.4f px (left alone %.4f, "
      "right alone %.4f; %s)\n",
      cal->used.size(), left.size(), cal->rms_px, cal->left_rms_px, cal->right_rms_px,
      refinement_name(kept));
  const Eigen::Vector3d t = cal->left_T_right.translation();
  std::printf("  baseline %.5f m, right camera at (%.5f, %.5f, %.5f) m in the left frame\n",
              cal->baseline_m, t.x(), t.y(), t.z());
  for (const auto* cam : {&cal->left, &cal->right}) {
    std::printf("  %s: fu %.4f fv %.4f cu %.4f cv %.4f k1 %.4g k2 %.4g p1 %.4g p2 %.4g\n",
                cam == &cal->left ? "left " : "right", cam->fu, cam->fv, cam->cu, cam->cv, cam->k1,
                cam->k2, cam->p1, cam->p2);
  }
  calibrate::SensorExtras right_extras = extras;
  right_extras.body_T_sensor = extras.body_T_sensor * cal->left_T_right;
  extras.comment = right_extras.comment =
      "vireo-calibrate stereo: " + std::to_string(cal->used.size()) + " pairs, RMS " +
      std::to_string(cal->rms_px) + " px";
  const fs::path out(dir);
  const fs::path lf = out / "cam_left" / "sensor.yaml", rf = out / "cam_right" / "sensor.yaml";
  if (!write_text(lf,
                  calibrate::sensor_yaml_text(calibrate::pinhole_camera_info(cal->left, extras))))
    return fail(lf.string() + ": cannot write");
  if (!write_text(rf, calibrate::sensor_yaml_text(
                          calibrate::pinhole_camera_info(cal->right, right_extras))))
    return fail(rf.string() + ": cannot write");
  if (c.rate_hz <= 0) {
    std::fprintf(stderr,
                 "%s: note: no --rate-hz: the files have no rate_hz (Vireo's reader needs it)\n",
                 kTool);
  }
  std::printf("wrote %s and %s\n", lf.string().c_str(), rf.string().c_str());
  return 0;
}

}  // namespace

static int run(int argc, char** argv) {
  CLI::App app("vireo-calibrate: omni and stereo checkerboard calibration, omni masks");
  app.set_version_flag("--version", std::string("vireo-calibrate ") + VIREO_VERSION);
  app.require_subcommand(1);

  Common omni_opts;
  std::vector<std::string> omni_images;
  std::string omni_out;
  bool mirror_reversed = true;
  CLI::App* omni = app.add_subcommand("omni", "calibrate an omni camera (cv::omnidir)");
  add_common(omni, omni_opts);
  omni->add_option("images", omni_images, "PNG images of the board")->required();
  omni->add_option("-o,--output", omni_out, "sensor.yaml to write")->required();
  omni->add_flag("--mirror-reversed,!--no-mirror-reversed", mirror_reversed,
                 "the image is a mirror image (default): write fv < 0, Vireo's right-handed "
                 "frame; --no-mirror-reversed writes cv::omnidir's fv > 0 as it is");

  std::string mask_image, mask_out;
  std::vector<std::string> polygons;
  double margin_px = 0;
  CLI::App* mask = app.add_subcommand("omni-mask", "find the mirror rim and centre, write a mask");
  mask->add_option("image", mask_image, "an omni PNG image")->required();
  mask->add_option("-o,--output", mask_out, "mask.png to write (non-zero = usable)")->required();
  mask->add_option("--add-polygon", polygons, "x1,y1,x2,y2,x3,y3[,...]: pixels to leave out")
      ->allow_extra_args(false);
  mask->add_option("--margin", margin_px, "shrink the ring by this many pixels on both edges");

  Common stereo_opts;
  std::vector<std::string> left, right;
  std::string stereo_out;
  CLI::App* stereo = app.add_subcommand("stereo", "calibrate a stereo pair (cv::stereoCalibrate)");
  add_common(stereo, stereo_opts);
  stereo->add_option("--left", left, "left PNG images")->required();
  stereo->add_option("--right", right, "right PNG images, in the same order")->required();
  stereo->add_option("-o,--output", stereo_out, "directory for cam_left/ and cam_right/sensor.yaml")
      ->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(std::string(e.what()) + " (see --help)");  // one line, not CLI11's two
  }
  if (*omni) return run_omni(omni_opts, omni_images, omni_out, mirror_reversed);
  if (*mask) return run_mask(mask_image, mask_out, polygons, margin_px);
  return run_stereo(stereo_opts, left, right, stereo_out);
}

int main(int argc, char** argv) {
  return vireo::tools::guarded_main("vireo-calibrate", run, argc, argv);
}
