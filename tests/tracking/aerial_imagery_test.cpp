// The tracker on real aerial photographs (Debian opencv-doc's aero1.jpg, an oblique photo of a
// town: an industrial site, blocks of flats, forest, a lake). No aerial video is available
// offline, so the sequences are made from the photo by known camera motion: each 640x480 frame is
// the photo warped by a known homography (cv::warpPerspective), then sensor noise and optionally
// JPEG compression at quality 70 (like the video link). Truth is the homography applied to the
// photo point under the selected box. Then: loss and re-acquisition under an occluder cut from
// elsewhere in the photo, and a closed loop with the real Servoing and fuzzy controllers driving a
// virtual pan-tilt camera that looks at the photo as a flat ground plane.
//
// What this is not: a flight video. The warps have no parallax, no motion blur, and no lighting
// change beyond the noise and compression added here (docs/tracking.md, "On real aerial imagery").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "control/servoing.h"
#include "tracking/scenes.h"
#include "tracking/tracker.h"

namespace vireo::tracking {
namespace {

using testing::box_at;

constexpr std::int64_t kFrameNs = 33'333'333;  // 30 Hz
constexpr double kFrameS = 1.0 / 30;
const cv::Size kFrame(640, 480);
const cv::Point2d kFrameCentre(319.5, 239.5);
constexpr double kFocalPx = 686;  // cam_track: 50° horizontal field of view at 640 px

std::string data_file(const char* name) {
  std::string p = VIREO_AERIAL_DATA_DIR;
  p += '/';
  p += name;
  return p;
}

/// The photo in grey, or empty (the caller fails the test).
cv::Mat load_grey(const char* name) {
  return cv::imread(data_file(name), cv::IMREAD_GRAYSCALE);
}

cv::Point2d apply(const cv::Matx33d& H, cv::Point2d p) {
  const cv::Vec3d v = H * cv::Vec3d(p.x, p.y, 1);
  return {v[0] / v[2], v[1] / v[2]};
}

double dist(cv::Point2d a, cv::Point2d b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

cv::Matx33d translation(cv::Point2d t) {
  return {1, 0, t.x, 0, 1, t.y, 0, 0, 1};
}

/// Rotation by `angle_rad` and scaling by `zoom` about the origin.
cv::Matx33d similarity(double zoom, double angle_rad) {
  const double c = zoom * std::cos(angle_rad), s = zoom * std::sin(angle_rad);
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}

/// The image of a camera rotated by (pitch, yaw) about its centre: K R K^-1 with the frame's
/// focal length, a mild perspective (keystone) change.
cv::Matx33d perspective(double pitch_rad, double yaw_rad) {
  const cv::Matx33d K(kFocalPx, 0, kFrameCentre.x, 0, kFocalPx, kFrameCentre.y, 0, 0, 1);
  const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  const double cy = std::cos(yaw_rad), sy = std::sin(yaw_rad);
  const cv::Matx33d Rx(1, 0, 0, 0, cp, -sp, 0, sp, cp), Ry(cy, 0, sy, 0, 1, 0, -sy, 0, cy);
  return K * Ry * Rx * K.inv();
}

/// frame_H_photo of a view: the photo point `look_at` at the frame centre, zoomed and rotated,
/// then the perspective change.
cv::Matx33d view(cv::Point2d look_at, double zoom, double angle_rad = 0, double pitch_rad = 0,
                 double yaw_rad = 0) {
  return perspective(pitch_rad, yaw_rad) * translation(kFrameCentre) * similarity(zoom, angle_rad) *
         translation(-look_at);
}

/// True when the whole frame comes from inside the photo (no border fill in the frame).
bool inside_photo(const cv::Matx33d& frame_H_photo, cv::Size photo) {
  const cv::Matx33d photo_H_frame = frame_H_photo.inv();
  for (const cv::Point2d c : {cv::Point2d(-0.5, -0.5), cv::Point2d(639.5, -0.5),
                              cv::Point2d(-0.5, 479.5), cv::Point2d(639.5, 479.5)}) {
    const cv::Point2d p = apply(photo_H_frame, c);
    if (p.x < 0 || p.y < 0 || p.x > photo.width - 1 || p.y > photo.height - 1) return false;
  }
  return true;
}

/// What the camera and the link add to a warped photo.
struct Degradation {
  double noise_grey = 2.0;  ///< Gaussian sensor noise (sigma, grey levels)
  int jpeg_quality = 0;     ///< 0: none; else encode and decode at this quality
};

cv::Mat render(const cv::Mat& photo, const cv::Matx33d& frame_H_photo, const Degradation& d,
               std::uint64_t seed) {
  cv::Mat f;
  cv::warpPerspective(photo, f, cv::Mat(frame_H_photo), kFrame, cv::INTER_LINEAR,
                      cv::BORDER_REPLICATE);
  testing::add_noise(f, d.noise_grey, seed);
  if (d.jpeg_quality > 0) {
    std::vector<unsigned char> bytes;
    cv::imencode(".jpg", f, bytes, {cv::IMWRITE_JPEG_QUALITY, d.jpeg_quality});
    f = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  }
  return f;
}

/// Spots in aero1 (photo pixels).
const cv::Point2d kIndustrial(300, 255);  ///< roofs, roads, yards: many strong corners
const cv::Point2d kForest(450, 350);      ///< the wood below the site: half the contrast

class AerialImagery : public ::testing::Test {
 protected:
  void SetUp() override {
    photo = load_grey("aero1.jpg");
    ASSERT_FALSE(photo.empty())
        << "cannot read " << data_file("aero1.jpg")
        << ": the real aerial photos come with Debian's opencv-doc (./vireo setup installs it)";
  }
  cv::Mat photo;
};

/// One run of a sequence: the box selected at frame 0 around the spot, then tracked.
struct SequenceRun {
  Selection selection;
  int frames = 0, tracking = 0;
  double worst_px = 0, sum2 = 0;  ///< against the truth
  double worst_wrong_px = 0;      ///< against the deliberately wrong truth, when given
  bool views_inside = true;
  std::string first_problem;
  double rms() const { return std::sqrt(sum2 / std::max(1, tracking)); }
};

using ViewFn = std::function<cv::Matx33d(int)>;

SequenceRun run_sequence(const cv::Mat& photo, const ViewFn& frame_H_photo, int frames,
                         cv::Point2d spot, const Degradation& d, int box_px = 64,
                         const ViewFn& wrong_H = nullptr) {
  SequenceRun run;
  FrameRing ring;
  Tracker tracker;
  for (int i = 0; i < frames; ++i) {
    const cv::Matx33d H = frame_H_photo(i);
    run.views_inside = run.views_inside && inside_photo(H, photo.size());
    ring.push(render(photo, H, d, 500 + i), i * kFrameNs, i);
    const cv::Point2d truth = apply(H, spot);
    if (i == 0) {
      run.selection = tracker.select(ring, box_at(truth, box_px, box_px), 0);
      if (!run.selection.accepted) {
        run.first_problem = "rejected: " + run.selection.reason;
        return run;
      }
      continue;
    }
    const TrackResult r = tracker.track(ring.newest());
    ++run.frames;
    if (r.state != TrackState::tracking) {
      if (run.first_problem.empty()) {
        run.first_problem = "frame " + std::to_string(i) + ": " + r.reason;
      }
      continue;
    }
    ++run.tracking;
    const double e = dist(r.centre_px, truth);
    run.worst_px = std::max(run.worst_px, e);
    run.sum2 += e * e;
    if (wrong_H) {
      run.worst_wrong_px = std::max(run.worst_wrong_px, dist(r.centre_px, apply(wrong_H(i), spot)));
    }
  }
  return run;
}

/// A view parametrised by the photo point at the frame centre at frame 0.
using ViewAt = std::function<cv::Matx33d(cv::Point2d look_at, int i)>;

/// A look-at point (the photo point at the frame centre at frame 0) `offset_px` from the spot
/// for which every frame of the sequence lies inside the photo and the spot stays 48 px inside
/// every frame; the nearest the photo's centre of those tried. offset 0: the spot itself, else
/// the nearest to the photo's centre that works.
cv::Point2d choose_look_at(const cv::Mat& photo, const ViewAt& v, int frames, cv::Point2d spot,
                           double offset_px = 0) {
  const cv::Point2d centre((photo.cols - 1) / 2.0, (photo.rows - 1) / 2.0);
  auto fits = [&](cv::Point2d look) {
    for (int i = 0; i < frames; ++i) {
      const cv::Matx33d H = v(look, i);
      const cv::Point2d s = apply(H, spot);
      if (!inside_photo(H, photo.size()) || s.x < 48 || s.y < 48 || s.x > 640 - 48 ||
          s.y > 480 - 48) {
        return false;
      }
    }
    return true;
  };
  std::optional<cv::Point2d> best;
  for (double r = offset_px; r <= offset_px + 200 && !best; r += 10) {
    for (int k = 0; k < (r > 0 ? 24 : 1); ++k) {
      const cv::Point2d look =
          spot + r * cv::Point2d(std::cos(k * M_PI / 12), std::sin(k * M_PI / 12));
      if ((!best || dist(look, centre) < dist(*best, centre)) && fits(look)) best = look;
    }
  }
  if (!best) ADD_FAILURE() << "no view keeps the sequence inside the photo";
  return best.value_or(centre);
}

void report(const char* name, const SequenceRun& r) {
  std::printf(
      "%-40s features %3d texture %5.1f  tracking %3d/%3d  RMS %.3f px  worst %.3f px%s%s\n", name,
      r.selection.features, r.selection.texture_grey, r.tracking, r.frames, r.rms(), r.worst_px,
      r.first_problem.empty() ? "" : "  first problem: ", r.first_problem.c_str());
}

// --- 1. Known camera motion ----------------------------------------------------------------

/// One motion of the camera over the photo: the view at frame i, and a deliberately wrong
/// truth (the same motion missing one part) that the error bar must reject.
struct Motion {
  const char* name;
  int frames;
  double bar_px;
  ViewAt view, wrong;
  double centre_offset_px = 0;  ///< of the view's centre from the spot (photo pixels)
};

void follow(const cv::Mat& photo, const Motion& m) {
  for (const cv::Point2d spot : {kIndustrial, kForest}) {
    const cv::Point2d look = choose_look_at(photo, m.view, m.frames, spot, m.centre_offset_px);
    for (const int quality : {0, 70}) {
      const std::string name = std::string(m.name) +
                               (spot == kIndustrial ? ", industrial" : ", forest") +
                               (quality ? ", noise 2 + JPEG 70" : ", noise 2");
      const SequenceRun r = run_sequence(
          photo, [&](int i) { return m.view(look, i); }, m.frames, spot, {2.0, quality}, 64,
          [&](int i) { return m.wrong(look, i); });
      report(name.c_str(), r);
      ASSERT_TRUE(r.selection.accepted) << name << ": " << r.selection.reason;
      EXPECT_TRUE(r.views_inside) << name;
      EXPECT_EQ(r.tracking, r.frames) << name << ": " << r.first_problem;
      EXPECT_LT(r.worst_px, m.bar_px) << name;
      EXPECT_GT(r.worst_wrong_px, m.bar_px) << name << ": the bar does not see the wrong truth";
      ::testing::Test::RecordProperty(name + ": worst_err_px", std::to_string(r.worst_px));
    }
  }
}

/// Irregular sub-pixel steps, about 0.75 px a frame (frame pixels).
cv::Point2d drift(int i) {
  return {0.63 * i + 0.2 * std::sin(i), -0.41 * i + 0.3 * std::cos(0.7 * i)};
}

TEST_F(AerialImagery, PureSubPixelTranslationIsFollowedToAFractionOfAPixel) {
  // 3 s, 57 x 37 px in all. The photo is 640x480 too: at 1.25x the frame is a 512x384 px window.
  // Wrong truth: the same motion rounded to whole pixels.
  follow(photo, {"translation", 90, 0.25,
                 [](cv::Point2d look, int i) { return translation(drift(i)) * view(look, 1.25); },
                 [](cv::Point2d look, int i) {
                   const cv::Point2d t = drift(i);
                   return translation({std::round(t.x), std::round(t.y)}) * view(look, 1.25);
                 }});
}

TEST_F(AerialImagery, RotationAndZoomAreFollowedToAFewPixels) {
  // 4 s: the view turns 20° and zooms from 1.5x to 1.9x (+27 %) about a point 50 px (photo)
  // from the spot, so the spot also swings through the frame, while drifting. Wrong truth: the
  // same without the rotation.
  constexpr int kFrames = 120;
  auto zoom = [](int i) { return 1.5 * std::pow(1.9 / 1.5, i / double(kFrames)); };
  follow(photo, {"rotation+zoom", kFrames, 6.0,
                 [=](cv::Point2d look, int i) {
                   return translation(0.5 * drift(i)) * view(look, zoom(i), 0.35 * i / kFrames);
                 },
                 [=](cv::Point2d look, int i) {
                   return translation(0.5 * drift(i)) * view(look, zoom(i), 0.0);
                 },
                 50});
}

TEST_F(AerialImagery, MildPerspectiveChangeIsFollowedToAFewPixels) {
  // 4 s: the camera pitches 8° and yaws 6° about its centre (keystone) while the view drifts.
  // Wrong truth: the drift without the camera's rotation.
  constexpr int kFrames = 120;
  follow(photo,
         {"perspective", kFrames, 1.0,
          [=](cv::Point2d look, int i) {
            const double a = i / double(kFrames);
            return view(look, 1.5, 0, 0.14 * std::sin(0.5 * M_PI * a), 0.10 * a) *
                   translation(-0.4 * drift(i));
          },
          [=](cv::Point2d look, int i) { return view(look, 1.5) * translation(-0.4 * drift(i)); }});
}

// --- Loss and re-acquisition ----------------------------------------------------------------

TEST_F(AerialImagery, OccluderFromElsewhereInThePhotoIsLostWithoutJumpsThenReacquired) {
  // The view drifts (the target moves ~0.75 px a frame in the frame); for 2 s at 30 Hz a 96x96
  // patch cut from another part of the same photo (the blocks of flats at the top left) covers
  // the target and moves with it.
  constexpr int kFrames = 130, kOccBegin = 30, kOccEnd = 90;
  const cv::Point2d spot = kIndustrial, elsewhere(150, 130);
  auto H = [&](int i) { return translation(drift(i)) * view(cv::Point2d(330, 230), 1.25); };
  FrameRing ring;
  Tracker tracker;
  int lost_at = -1, reacquired_at = -1, tracking_while_occluded = 0, lost_again = 0;
  double max_step_px = 0, max_off_truth_px = 0, error_after = 1e9, worst_after = 0;
  cv::Point2d last_centre;
  for (int i = 0; i < kFrames; ++i) {
    cv::Mat f = render(photo, H(i), {2.0, 70}, 900 + i);
    const cv::Point2d truth = apply(H(i), spot);
    if (i >= kOccBegin && i < kOccEnd) {
      const cv::Point2d from = apply(H(i), elsewhere);
      const cv::Rect src(cvRound(from.x) - 48, cvRound(from.y) - 48, 96, 96);
      const cv::Rect dst(cvRound(truth.x) - 48, cvRound(truth.y) - 48, 96, 96);
      ASSERT_EQ((src & cv::Rect(0, 0, 640, 480)), src);
      ASSERT_EQ((dst & cv::Rect(0, 0, 640, 480)), dst);
      f(src).clone().copyTo(f(dst));
    }
    ring.push(f, i * kFrameNs, i);
    if (i == 0) {
      const Selection s = tracker.select(ring, box_at(truth, 64, 64), 0);
      ASSERT_TRUE(s.accepted) << s.reason;
      last_centre = s.result.centre_px;
      continue;
    }
    const TrackResult r = tracker.track(ring.newest());
    if (i < kOccBegin) {
      ASSERT_EQ(r.state, TrackState::tracking) << "frame " << i << ": " << r.reason;
    } else if (i < kOccEnd) {
      if (r.state == TrackState::tracking) ++tracking_while_occluded;
      if (r.state == TrackState::lost && lost_at < 0) lost_at = i;
      // No wild jumps: coasting extrapolates the last velocity, lost holds the last position.
      max_step_px = std::max(max_step_px, dist(r.centre_px, last_centre));
      max_off_truth_px = std::max(max_off_truth_px, dist(r.centre_px, truth));
      EXPECT_FALSE(r.reason.empty());
    } else if (r.state == TrackState::tracking) {
      if (reacquired_at < 0) reacquired_at = i;
      error_after = dist(r.centre_px, truth);
      worst_after = std::max(worst_after, error_after);
    } else if (reacquired_at >= 0) {
      ++lost_again;
    }
    last_centre = r.centre_px;
  }
  std::printf(
      "occlusion: lost at %d (occluded from %d), tracking while occluded %d, max step "
      "%.2f px, max off truth %.1f px, re-acquired at %d (uncovered at %d), error after "
      "%.3f px (worst %.3f)\n",
      lost_at, kOccBegin, tracking_while_occluded, max_step_px, max_off_truth_px, reacquired_at,
      kOccEnd, error_after, worst_after);
  EXPECT_EQ(tracking_while_occluded, 0);
  EXPECT_GE(lost_at, kOccBegin);
  EXPECT_LE(lost_at, kOccBegin + 6);  // coast_frames = 5
  EXPECT_LT(max_step_px, 8.0);        // the target itself moves ~0.75 px a frame
  EXPECT_LT(max_off_truth_px, 60.0);  // 60 frames of drift, held at the last position
  EXPECT_GE(reacquired_at, kOccEnd);
  EXPECT_LE(reacquired_at, kOccEnd + 3);
  EXPECT_EQ(lost_again, 0);
  EXPECT_LT(worst_after, 0.5);
}

// --- Closed loop ---------------------------------------------------------------------------

/// A virtual pan-tilt camera over the photo taken as a flat ground plane, 0.12 m a photo pixel
/// (77 x 58 m), north up. The vehicle hovers 50 m up, 50 m south of the target, the platform
/// tilted 45° down (as in manual.yaml), and sways
/// (position, yaw, roll, pitch: the disturbance); the platform pans about the body's z axis and
/// tilts down about the panned y axis, its servos modelled as sim::Servo (first-order lag 0.08 s,
/// 120°/s). The camera is the 50° cam_track (686 px focal length) at the vehicle's centre.
struct GroundCamera {
  static constexpr double kGsd_m = 0.12;  ///< metres per photo pixel
  static constexpr double kHeight_m = 50;

  cv::Size photo;
  /// World NED (m) of a photo pixel: north = up the photo, east = right.
  cv::Vec3d world_of(cv::Point2d px) const {
    return {-(px.y - (photo.height - 1) / 2.0) * kGsd_m, (px.x - (photo.width - 1) / 2.0) * kGsd_m,
            0};
  }

  static cv::Matx33d rot_z(double a) {
    return {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
  }
  static cv::Matx33d rot_y(double a) {
    return {std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)};
  }
  static cv::Matx33d rot_x(double a) {
    return {1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)};
  }

  /// frame_H_photo for the vehicle at world_p_m with attitude (roll, pitch, yaw) and the
  /// platform at (pan, tilt).
  cv::Matx33d frame_H_photo(cv::Vec3d world_p_m, double roll, double pitch, double yaw, double pan,
                            double tilt) const {
    const cv::Vec3d d(std::cos(tilt) * std::cos(pan), std::cos(tilt) * std::sin(pan),
                      std::sin(tilt));
    const cv::Vec3d r(-std::sin(pan), std::cos(pan), 0);
    const cv::Vec3d y = d.cross(r);
    const cv::Matx33d body_R_camera(r[0], y[0], d[0], r[1], y[1], d[1], r[2], y[2], d[2]);
    const cv::Matx33d world_R_camera = rot_z(yaw) * rot_y(pitch) * rot_x(roll) * body_R_camera;
    const double g = kGsd_m, u0 = (photo.width - 1) / 2.0, v0 = (photo.height - 1) / 2.0;
    const cv::Matx33d ground_minus_camera(0, -g, g * v0 - world_p_m[0],  //
                                          g, 0, -g * u0 - world_p_m[1],  //
                                          0, 0, -world_p_m[2]);
    const cv::Matx33d K(kFocalPx, 0, kFrameCentre.x, 0, kFocalPx, kFrameCentre.y, 0, 0, 1);
    return K * world_R_camera.t() * ground_minus_camera;
  }
};

/// sim::Servo's model: command 0..255 linear over [min, max] rad, first-order lag, rate limit.
struct ServoModel {
  double min_rad, max_rad, angle_rad;
  double cmd = 0;
  double angle_of(double c) const { return min_rad + (max_rad - min_rad) * c / 255; }
  void step(double dt_s) {
    const double target = angle_of(std::clamp(cmd, 0.0, 255.0));
    const double limit = 120 * M_PI / 180 * dt_s;
    angle_rad += std::clamp((target - angle_rad) * (1 - std::exp(-dt_s / 0.08)), -limit, limit);
  }
};

std::unique_ptr<control::ControllerSet> default_controllers() {
  std::map<std::string, std::string> texts;
  for (auto name : control::kSlotNames) {
    std::string path = VIREO_CONTROLLERS_DIR;
    path += '/';
    path += name;
    path += ".json";
    std::ifstream in(path);
    std::ostringstream text;
    text << in.rdbuf();
    texts[std::string(name)] = text.str();
  }
  auto set = control::ControllerSet::create(texts);
  EXPECT_TRUE(set.ok()) << set.error();
  return set.ok() ? std::move(*set) : nullptr;
}

struct LoopRun {
  int frames = 0, tracked = 0, border_frames = 0, near_border = 0;
  double rms_px = 0, max_px = 0;              ///< true error from the image centre, after lock
  double drift_rms_px = 0, drift_max_px = 0;  ///< tracker centre minus truth
};

/// `closed`: the tracker and the servoing drive the platform; else the platform holds still.
LoopRun run_loop(const cv::Mat& photo, bool closed, double duration_s) {
  const GroundCamera cam{photo.size()};
  const cv::Vec3d target_w = cam.world_of(kIndustrial);
  const double tilt0 = 45 * M_PI / 180;
  const cv::Vec3d hover_w =
      target_w + cv::Vec3d(-GroundCamera::kHeight_m / std::tan(tilt0), 0, -GroundCamera::kHeight_m);
  ServoModel pan{-M_PI / 2, M_PI / 2, 0}, tilt{-M_PI / 6, M_PI / 2, tilt0};
  pan.cmd = 127.5;
  tilt.cmd = 255 * (tilt0 - tilt.min_rad) / (tilt.max_rad - tilt.min_rad);
  auto controllers = default_controllers();
  if (!controllers) return {};
  std::optional<control::Servoing> servo;
  FrameRing ring;
  Tracker tracker;
  LoopRun run;
  double sum2 = 0, drift2 = 0;
  const int frames = static_cast<int>(duration_s * 30);
  for (int i = 0; i < frames; ++i) {
    const double t = i * kFrameS;
    const double w = 2 * M_PI;
    const cv::Vec3d p_w =
        hover_w + cv::Vec3d(2.0 * std::sin(w * 0.25 * t), 3.0 * std::sin(w * 0.15 * t + 1),
                            1.0 * std::sin(w * 0.1 * t));
    const double yaw = 0.15 * std::sin(w * 0.2 * t);
    const double roll = 4 * M_PI / 180 * std::sin(w * 0.5 * t);
    const double pitch = 3 * M_PI / 180 * std::sin(w * 0.4 * t + 0.5);
    const cv::Matx33d H = cam.frame_H_photo(p_w, roll, pitch, yaw, pan.angle_rad, tilt.angle_rad);
    const cv::Point2d truth = apply(H, kIndustrial);
    if (!inside_photo(H, photo.size())) ++run.border_frames;
    {  // the tracker's surroundings of the target (box, margin, pyramid) come from the photo
      const cv::Matx33d photo_H_frame = H.inv();
      for (const cv::Point2d c : {cv::Point2d(-96, -96), cv::Point2d(96, -96), cv::Point2d(-96, 96),
                                  cv::Point2d(96, 96)}) {
        const cv::Point2d p = apply(photo_H_frame, truth + c);
        if (p.x < 0 || p.y < 0 || p.x > photo.cols - 1 || p.y > photo.rows - 1) ++run.near_border;
      }
    }
    if (closed) {
      ring.push(render(photo, H, {2.0, 70}, 3000 + i), i * kFrameNs, i);
      if (i == 6) {  // 0.2 s: the operator's box around the spot
        const Selection s = tracker.select(ring, box_at(truth, 64, 64), i);
        EXPECT_TRUE(s.accepted) << s.reason;
        control::ServoConfig cfg;  // 640x480, heading off (the hand-over stays off: pan < 60°)
        servo.emplace(*controllers, cfg, pan.cmd, tilt.cmd);
      }
      const TrackResult r = tracker.track(ring.newest());
      if (servo) {
        std::optional<std::pair<double, double>> target;
        if (r.valid()) target = std::make_pair(r.centre_px.x, r.centre_px.y);
        const control::ServoTick tick = servo->tick(target, yaw);
        pan.cmd = tick.pan_cmd;
        tilt.cmd = tick.tilt_cmd;
        if (r.valid()) {
          ++run.tracked;
          const double d = dist(r.centre_px, truth);
          drift2 += d * d;
          run.drift_max_px = std::max(run.drift_max_px, d);
        }
      }
    }
    if (i >= 6) {  // after lock
      const double e = dist(truth, cv::Point2d(320, 240));
      sum2 += e * e;
      run.max_px = std::max(run.max_px, e);
      ++run.frames;
    }
    for (int k = 0; k < 10; ++k) {
      pan.step(kFrameS / 10);
      tilt.step(kFrameS / 10);
    }
  }
  run.rms_px = std::sqrt(sum2 / std::max(1, run.frames));
  run.drift_rms_px = std::sqrt(drift2 / std::max(1, run.tracked));
  return run;
}

TEST_F(AerialImagery, ClosedLoopKeepsTheSpotCentredWhileTheVehicleSways) {
  const LoopRun open = run_loop(photo, false, 20);
  const LoopRun loop = run_loop(photo, true, 20);
  std::printf(
      "closed loop, 20 s: error RMS %.2f px, max %.2f px; tracked %d/%d frames; tracker "
      "- truth RMS %.2f px, max %.2f px; frames with border fill %d (open loop: RMS %.1f "
      "px, max %.1f px)\n",
      loop.rms_px, loop.max_px, loop.tracked, loop.frames, loop.drift_rms_px, loop.drift_max_px,
      loop.border_frames, open.rms_px, open.max_px);
  EXPECT_EQ(loop.near_border, 0) << "the target's surroundings left the photo";
  EXPECT_GT(open.max_px, 100) << "the disturbance is too weak to test the loop";
  EXPECT_EQ(loop.tracked, loop.frames);
  EXPECT_LE(loop.rms_px, 15);  // issue 7's bars
  EXPECT_LE(loop.max_px, 60);
  EXPECT_LT(loop.drift_max_px, 8);
  RecordProperty("rms_err_px", std::to_string(loop.rms_px));
  RecordProperty("max_err_px", std::to_string(loop.max_px));
}

}  // namespace
}  // namespace vireo::tracking
