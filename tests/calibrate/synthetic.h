// Synthetic checkerboard images with exact truth: every pixel's ray (through Vireo's own camera
// models) is intersected with the board plane at a known pose and coloured by the square it hits,
// with 3x3 supersampling (anti-aliasing) and a little seeded noise.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "calibrate/board.h"
#include "camera/omni.h"
#include "camera/pinhole.h"
#include "geometry/frames.h"

namespace vireo::calibrate::test {

/// The board seen from the camera (camera_T_board: board coordinates to camera coordinates):
/// black and white squares around the inner corners, a white margin one square wide, grey
/// background. CV_8UC1.
cv::Mat render_board(const camera::OmniCamera& camera, const Board& board,
                     const geometry::Pose& camera_T_board, std::uint64_t seed = 1);
cv::Mat render_board(const camera::PinholeCamera& camera, const Board& board,
                     const geometry::Pose& camera_T_board, std::uint64_t seed = 1);

/// A board pose whose centre lies `distance_m` from the camera along the direction
/// (polar angle `theta_rad` from the camera z axis, azimuth `phi_rad` about it), facing the
/// camera, then tilted about its own x and y axes and turned about its normal.
geometry::Pose board_pose(const Board& board, double theta_rad, double phi_rad, double distance_m,
                          double tilt_x_rad, double tilt_y_rad, double turn_rad);

/// A varied set of board poses around an omni camera (the ring between 60 and 105 degrees from
/// the mirror axis) and in front of a pinhole stereo pair.
std::vector<geometry::Pose> omni_poses(const Board& board);
std::vector<geometry::Pose> stereo_poses(const Board& board);

/// Uniform grey with seeded noise, no board.
cv::Mat blank_image(int width, int height, std::uint64_t seed = 7);

}  // namespace vireo::calibrate::test
