/// @file
/// Yaw from the omni camera: the visual compass (paper §3.4, eqs. 7-9; design.md §4).
///
/// Each frame's panorama (panorama.h, levelled with the current roll/pitch when given) is
/// compared with a keyframe's: the yaw between them is the circular column shift that best aligns
/// them (eq. 8: least sum of squared differences = largest circular cross-correlation, computed
/// by FFT over the columns and summed over the rows), interpolated to a fraction of a column
/// (parabola through the peak), yaw = shift * 2 pi / W (eq. 9, full circle). Yaw is relative to
/// the first frame and unwrapped; a new keyframe is taken when the match weakens or the yaw has
/// moved far from the keyframe's. When the keyframe no longer matches (a sudden change of view),
/// the frame is matched with the previous frame instead (when that one had a yaw) and becomes
/// the keyframe; a frame that matches neither gets no yaw.
///
/// Sign: yaw is positive turning right (about the body's down axis, NED/FRD). A feature at level
/// azimuth a (column a W / 2 pi) moves to a - dyaw, so the panorama shifts by -dyaw.
///
/// Thread-safety: none; one thread per VisualCompass.
#pragma once

#include <opencv2/core/mat.hpp>

#include <optional>
#include <string>

#include "attitude/panorama.h"
#include "camera/omni.h"
#include "geometry/frames.h"

namespace vireo::attitude {

/// Best circular shift s (columns, sub-column) with cur(h, j + s) ~ key(h, j).
struct ShiftMatch {
  double shift_cols = 0;  ///< in (-W/2, W/2]
  int peak_col = 0;       ///< the integer shift of the best match, 0..W-1
  double score = 0;       ///< normalised correlation at the peak, -1..1
};

/// Row-wise forward DFT of a panorama (CV_32F, H x W), for reuse against several frames.
cv::Mat panorama_spectrum(const cv::Mat& panorama);

/// The FFT form: O(H W log W). `energy_*` are the panoramas' sums of squares (for the score).
/// `whitening` in [0, 1] divides the cross-power spectrum by its magnitude to that power (1 =
/// phase correlation: sharper peak, more noise; 0 = plain correlation). The score is always the
/// plain normalised correlation at the chosen shift.
ShiftMatch match_spectra(const cv::Mat& spectrum_cur, const cv::Mat& spectrum_key,
                         double energy_cur, double energy_key, double whitening = 0);

/// The same match from the panoramas themselves (spectra computed here).
ShiftMatch match_shift_fft(const cv::Mat& cur, const cv::Mat& key);

/// Brute force over every shift (eq. 8, sum of squared differences): O(H W^2). The oracle of the
/// FFT form and the baseline of the benchmark; gives the same result to float rounding.
ShiftMatch match_shift_brute(const cv::Mat& cur, const cv::Mat& key);

/// Ready a panorama for matching: subtract from each usable sample the mean of its row's usable
/// samples within a Gaussian of `highpass_sigma_cols` (circular; 0 = the whole row's mean), and
/// zero the unusable ones (masked struts, pixels off the mirror take no part in the match).
/// The high-pass keeps broad blobs (the sky around a low sun) from dominating the match: cut by
/// a strut mask, a broad blob drags a plain correlation peak by degrees. Returns the sum of
/// squares.
double prepare_panorama(cv::Mat& panorama, const cv::Mat& usable, double highpass_sigma_cols = 0);

struct CompassConfig {
  PanoramaConfig panorama;
  bool level = true;       ///< level the panorama with the given roll/pitch
  double min_score = 0.5;  ///< below: no estimate this frame
  /// A frame whose score falls below this fraction of the keyframe's first score (its match
  /// with the next frame: what the keyframe gives before the view changes) becomes the keyframe.
  double keyframe_score_ratio = 0.8;
  double keyframe_angle_deg = 90;    ///< yaw moved this far from the keyframe: new keyframe
  double min_usable_fraction = 0.4;  ///< of the panorama's samples
  double min_rms_grey = 1.5;         ///< texture: RMS of the zero-mean panorama, grey levels
  double whitening = 0;              ///< see match_spectra
  double highpass_sigma_cols = 8;    ///< see prepare_panorama
};

struct CompassEstimate {
  bool valid = false;
  std::string reason;
  double yaw_rad = 0;  ///< relative to the first frame, unwrapped; 0 when !valid
  double score = 0;    ///< match score against the keyframe
  double shift_cols = 0;
  int keyframe_switches = 0;  ///< since construction / reset
};

class VisualCompass {
 public:
  VisualCompass(const camera::OmniCamera& camera, const geometry::Pose& body_T_camera,
                const cv::Mat& mask, const CompassConfig& config = {});

  /// Yaw of a BGR frame. `roll_pitch` (body, radians; yaw ignored): the current estimate, used
  /// to level the panorama when config.level; nullopt = the last one given (level at start).
  CompassEstimate update(const cv::Mat& bgr,
                         const std::optional<geometry::EulerZyx>& roll_pitch = std::nullopt);

  /// Forget the keyframe: the next frame is yaw 0 again.
  void reset();

  const PanoramaSampler& sampler() const { return sampler_; }
  /// The last frame's prepared panorama (zero-mean rows) and the keyframe's, for overlays/tests.
  const cv::Mat& panorama() const { return pano_; }
  const cv::Mat& keyframe_panorama() const { return key_pano_; }

 private:
  PanoramaSampler sampler_;
  CompassConfig config_;
  camera::OmniCamera camera_;
  geometry::EulerZyx level_{};
  bool has_key_ = false;
  cv::Mat pano_, usable_, spectrum_, key_pano_, key_spectrum_;
  double key_energy_ = 0;
  double key_ref_score_ = 0;  ///< 0: the keyframe has not been matched yet
  cv::Mat prev_spectrum_;     ///< the previous frame's, when it had a yaw
  double prev_energy_ = 0;
  bool has_prev_ = false;
  double key_yaw_rad_ = 0;
  double last_yaw_rad_ = 0;
  int switches_ = 0;
};

}  // namespace vireo::attitude
