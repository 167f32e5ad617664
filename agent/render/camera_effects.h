/// @file
/// The camera effects a real sensor adds beyond the optics blur and read noise of RenderState:
/// vignetting, signal-dependent (shot) noise and JPEG-like compression. Pure functions of their
/// inputs (deterministic: integers or IEEE double without contraction), used by the renderers
/// through RenderState and exposed here for the simulator and the tests. Models and units:
/// docs/simulator-rendering.md, "Camera effects".
#pragma once

#include "camera/omni.h"
#include "camera/pinhole.h"

#include <opencv2/core/mat.hpp>

#include <cstdint>

namespace vireo::render {

/// Vignetting: the gain of each pixel relative to the image centre.
struct Vignetting {
  enum class Model {
    none,        ///< gain 1
    cos4,        ///< 1 - strength (1 - cos^4 theta), theta = the pixel ray's angle to the axis
    polynomial,  ///< 1 + k2 rho^2 + k4 rho^4, rho = radius from the principal point / half-diagonal
  };
  Model model = Model::none;
  double strength = 1;  ///< cos4: 0..1 (1 = the natural cos^4 falloff)
  double k2 = 0, k4 = 0;
};

/// The gain of the model for a pixel whose ray makes `cos_theta` with the optical axis and whose
/// normalised radius is `rho`.
double vignetting_gain(const Vignetting& v, double cos_theta, double rho);

/// Per-pixel gains (CV_32FC1, the camera's size) for RenderState::vignetting; empty for
/// Model::none. Precondition (omni): the model is not cos4 (the lens angle of a catadioptric
/// pixel is not the mirror ray's; use polynomial).
cv::Mat vignetting_map(const camera::PinholeCamera& camera, const Vignetting& v);
cv::Mat vignetting_map(const camera::OmniCamera& camera, const Vignetting& v);

/// Adds sensor noise of deviation sqrt(read_sigma^2 + shot_gain * I) grey levels to each byte
/// of value I (a Gaussian approximation of Poisson shot noise plus read noise; Irwin-Hall of
/// four uniform bytes, from 32 xorshift streams seeded by `seed`). In place, clipped to 0..255.
void add_shot_and_read_noise(cv::Mat& image, std::uint64_t seed, double read_sigma,
                             double shot_gain);

/// The lossy part of baseline JPEG at `quality` 1..100 (IJG scaling of the Annex K tables): BGR
/// to JFIF YCbCr, 4:2:0 chroma (2x2 mean), 8x8 DCT, quantisation, and back (libjpeg's "fancy"
/// triangle upsampling of the chroma). Entropy coding is lossless and left out. CV_8UC3 in and out.
void jpeg_round_trip(const cv::Mat& bgr, cv::Mat& out, int quality);

}  // namespace vireo::render
