/// @file
/// The omni camera's usable-pixel mask: the mirror rim (outer circle; beyond it the image is
/// black) and the centre (the camera's own reflection, a dark disc), found by image analysis, and
/// the user's polygons (struts) taken out.
///
/// Method (radial profiles): a first centre is the centroid of the bright pixels (Gaussian blur,
/// threshold between the dark level and the bright median). Along `azimuths` rays from it, the
/// rim edge is the outermost, the centre edge the innermost crossing of the half-way level between
/// the dark level and the ring's local brightness (interpolated to sub-pixel). Each set of edges
/// gets a robust circle fit (least squares, points beyond 3 MAD dropped, repeated); the centre of
/// the rim circle starts the next round (three rounds). Dark parts of the scene or struts only
/// spoil single rays, which the robust fit drops.
///
/// Pixel coordinates: (0, 0) is the centre of the top-left pixel (as camera/omni.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "base/result.h"

namespace vireo::calibrate {

struct Circle {
  double cu = 0, cv = 0;  ///< centre, pixels
  double radius_px = 0;
  int points = 0;          ///< edge points the fit kept
  double residual_px = 0;  ///< RMS distance of those points to the circle
};

struct MirrorCircles {
  Circle rim;  ///< outer edge of the mirror: usable inside
  /// The camera's reflection: usable outside. nullopt when no dark centre disc was found (then
  /// the mask keeps the centre).
  std::optional<Circle> centre;
};

struct MaskOptions {
  int azimuths = 720;          ///< rays around the ring
  double blur_sigma_px = 1.5;  ///< Gaussian blur before the analysis (noise)
  double min_contrast = 20;    ///< grey levels between dark and bright, else "no mirror found"
};

/// The two circles of an omni image (CV_8UC1 or CV_8UC3 BGR), or the reason they were not found
/// ("omni-mask: rim found on 12 of 720 rays, need 90").
base::Result<MirrorCircles, std::string> find_mirror_circles(const cv::Mat& image,
                                                             const MaskOptions& options = {});

using Polygon = std::vector<cv::Point2d>;

/// "x1,y1,x2,y2,x3,y3[,...]" (pixels, at least three points).
base::Result<Polygon, std::string> parse_polygon(const std::string& text);

/// CV_8UC1 of `size`: 255 where a pixel centre is within the rim, outside the centre disc (both
/// shrunk by `margin_px`), and in none of the polygons; 0 elsewhere.
cv::Mat make_mask(cv::Size size, const MirrorCircles& circles,
                  const std::vector<Polygon>& remove = {}, double margin_px = 0);

}  // namespace vireo::calibrate
