/// @file
/// The per-camera effects of a real camera that the simulator models on top of the renderer's
/// clean frame (docs/simulator.md, "Camera effects"): an auto-exposure loop and scripted
/// exposure swings, motion blur over an exposure time, vignetting, shot noise, gain and offset,
/// JPEG-like compression. Every one is off by default (the frame is then byte-identical to a
/// scenario without them). Pure: values in, values out.
#pragma once

#include <cstdint>
#include <string>

#include "camera/omni.h"
#include "camera/pinhole.h"
#include "geometry/frames.h"
#include "render/camera_effects.h"

namespace vireo::sim {

/// A discrete integral controller on the log of the measured mean brightness, acting with a
/// delay: the exposure of frame k + 1 is
///   e[k+1] = clamp(e[k] * (target / m[k - delay])^loop_gain, min, max)
/// where m[j] is the mean grey level of frame j (as delivered, before the JPEG round trip) and
/// e[0] = 1. For a scene of constant brightness and no clipping, x = log(m / target) follows
/// x[k+1] = x[k] - loop_gain * x[k - delay]. With delay 1 it is critically damped at
/// loop_gain 0.25 and overshoots above: after the scene doubles in brightness the mean goes
/// 2, 2, 1.52, 1.15, 0.97, 0.92 (8 % under), 0.93, ... times the target at loop_gain 0.4 (within
/// 5 % from the 7th frame on), 2, 2, 1.41, 1.00, 0.84, 0.84, 0.92, ... at 0.5; unstable at 1.
/// Frames that clip break the log-linear model (the loop then converges more slowly).
struct AutoExposureParams {
  bool enabled = false;
  double target = 110;         ///< grey levels, 10..245
  double loop_gain = 0.5;      ///< 0.01..0.95
  int delay_frames = 1;        ///< 0..5 frames between a frame and the exposure it sets
  double min = 0.25, max = 4;  ///< exposure limits (multiples of the scene's nominal)
};

/// Scripted exposure swings: the frame's gain is 1 + amplitude * s, with s = sin(2 pi t / period)
/// (period_s > 0) or, for period_s = 0, uniform in [-1, 1] drawn per frame from the seed.
struct ExposureSwingParams {
  double amplitude = 0;  ///< 0..0.5
  double period_s = 0;   ///< 0 = random per frame
};

struct CameraEffects {
  double exposure_s = 0;  ///< shutter time for motion blur, 0..0.1 s; 0 = no motion blur
  double gain = 1;        ///< analog gain before the 8-bit clip, 0.1..10
  double offset = 0;      ///< black level, grey levels, -64..64
  AutoExposureParams auto_exposure;
  ExposureSwingParams swing;
  render::Vignetting vignetting;
  double shot_noise_gain = 0;  ///< variance per grey level of signal, 0..4 (0 = none)
  int jpeg_quality = 0;        ///< 1..100; 0 = none
  /// A camera earlier in the rig whose auto-exposure and swing this one takes, frame by frame
  /// (a hardware-synchronised stereo pair); empty = its own.
  std::string exposure_from;
};

class AutoExposure {
 public:
  AutoExposure() = default;
  explicit AutoExposure(const AutoExposureParams& p) : p_(p) {}
  /// The exposure for the next frame (1 while disabled).
  double exposure() const { return e_; }
  /// Reports the mean grey level of the frame just taken with exposure().
  void measured(double mean);

 private:
  AutoExposureParams p_;
  double e_ = 1;
  double history_[8] = {};  ///< the last delay + 1 means, newest first
  int count_ = 0;
};

/// The swing's gain for frame `sequence` at `t_s`.
double swing_gain(const ExposureSwingParams& p, std::uint64_t seed, std::uint64_t sequence,
                  double t_s);

/// Image-space distance (pixels) the scene moves between two poses of the camera, the largest
/// over a 5x5 grid of pixels (pinhole) or 16 azimuths on 3 rings (omni); the ground is z = 0,
/// points beyond it (sky) at 10 km. How many sub-frames motion blur needs.
double image_motion_px(const camera::PinholeCamera& c, const geometry::Pose& a,
                       const geometry::Pose& b);
double image_motion_px(const camera::OmniCamera& c, double inner_px, double outer_px,
                       const geometry::Pose& a, const geometry::Pose& b);

/// The number of sub-frames for a blur of `motion_px`: spaced at most 0.5 px, 1 (no blur) below
/// 0.5 px, at most 24.
int motion_blur_samples(double motion_px);

}  // namespace vireo::sim
