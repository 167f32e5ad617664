#include "calibrate/synthetic.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <optional>

namespace vireo::calibrate::test {

namespace {

constexpr int kSuper = 3;
constexpr double kWhite = 215, kBlack = 35, kBackground = 120, kNoise = 1.0;

// Brightness where the ray from the camera centre along `ray` (camera frame) meets the board.
double shade(const Eigen::Vector3d& ray, const Board& b, const geometry::Pose& board_T_camera) {
  const Eigen::Vector3d o = board_T_camera.translation();
  const Eigen::Vector3d d = board_T_camera.linear() * ray;
  if (std::abs(d.z()) < 1e-12) return kBackground;
  const double s = -o.z() / d.z();
  if (s <= 0) return kBackground;
  const double x = (o.x() + s * d.x()) / b.square_m, y = (o.y() + s * d.y()) / b.square_m;
  // Squares span [-1, cols] x [-1, rows] (in squares); the white margin one more square out.
  if (x < -2 || y < -2 || x > b.cols + 1 || y > b.rows + 1) return kBackground;
  if (x < -1 || y < -1 || x > b.cols || y > b.rows) return kWhite;
  const long i = static_cast<long>(std::floor(x)), j = static_cast<long>(std::floor(y));
  return ((i + j) % 2 == 0) ? kBlack : kWhite;
}

template <class RayAt>
cv::Mat render(int width, int height, const Board& b, const geometry::Pose& camera_T_board,
               std::uint64_t seed, RayAt ray_at) {
  const geometry::Pose board_T_camera = camera_T_board.inverse();
  cv::Mat img(height, width, CV_8UC1);
  cv::RNG rng(seed);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      double sum = 0;
      for (int sj = 0; sj < kSuper; ++sj) {
        for (int si = 0; si < kSuper; ++si) {
          const double pu = u + (si + 0.5) / kSuper - 0.5, pv = v + (sj + 0.5) / kSuper - 0.5;
          const std::optional<Eigen::Vector3d> r = ray_at(pu, pv);
          sum += r ? shade(*r, b, board_T_camera) : 0.0;
        }
      }
      const double g = sum / (kSuper * kSuper) + rng.gaussian(kNoise);
      img.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(g);
    }
  }
  return img;
}

}  // namespace

cv::Mat render_board(const camera::OmniCamera& camera, const Board& board,
                     const geometry::Pose& camera_T_board, std::uint64_t seed) {
  return render(camera.width, camera.height, board, camera_T_board, seed, [&](double u, double v) {
    return camera.lift({u, v});
  });
}

cv::Mat render_board(const camera::PinholeCamera& camera, const Board& board,
                     const geometry::Pose& camera_T_board, std::uint64_t seed) {
  return render(camera.width, camera.height, board, camera_T_board, seed,
                [&](double u, double v) -> std::optional<Eigen::Vector3d> {
                  return camera.ray({u, v});
                });
}

geometry::Pose board_pose(const Board& board, double theta_rad, double phi_rad, double distance_m,
                          double tilt_x_rad, double tilt_y_rad, double turn_rad) {
  const Eigen::Vector3d d(std::sin(theta_rad) * std::cos(phi_rad),
                          std::sin(theta_rad) * std::sin(phi_rad), std::cos(theta_rad));
  // Board z along the viewing direction (the camera sees the board's front at -z), x across.
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(d);
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = d.cross(x);
  geometry::Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = d;
  R = R * Eigen::AngleAxisd(tilt_x_rad, Eigen::Vector3d::UnitX()).toRotationMatrix() *
      Eigen::AngleAxisd(tilt_y_rad, Eigen::Vector3d::UnitY()).toRotationMatrix() *
      Eigen::AngleAxisd(turn_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d centre((board.cols - 1) * board.square_m / 2,
                               (board.rows - 1) * board.square_m / 2, 0);
  geometry::Pose T = geometry::Pose::Identity();
  T.linear() = R;
  T.translation() = distance_m * d - R * centre;
  return T;
}

std::vector<geometry::Pose> omni_poses(const Board& board) {
  using geometry::rad;
  struct P {
    double theta, phi, dist, tx, ty, turn;
  };
  const P ps[] = {
      {70, 0, 0.45, 15, 0, 5},      {85, 40, 0.42, -10, 20, -10}, {100, 80, 0.45, 0, -15, 20},
      {75, 125, 0.40, 20, 10, 0},   {95, 170, 0.44, -20, 0, 30},  {80, 215, 0.42, 10, -20, -25},
      {105, 250, 0.50, -15, 15, 8}, {65, 290, 0.42, 0, 25, -5},   {90, 330, 0.40, 25, -10, 15},
      {85, 110, 0.55, 0, 0, 45},    {78, 300, 0.55, -25, 5, -40}, {98, 20, 0.48, 5, 25, 10},
      {45, 60, 0.35, 10, 0, 0},     {50, 200, 0.35, 0, 15, 20},   {55, 150, 0.40, -10, -10, 0},
  };
  std::vector<geometry::Pose> out;
  for (const P& p : ps) {
    out.push_back(
        board_pose(board, rad(p.theta), rad(p.phi), p.dist, rad(p.tx), rad(p.ty), rad(p.turn)));
  }
  return out;
}

std::vector<geometry::Pose> stereo_poses(const Board& board) {
  using geometry::rad;
  struct P {
    double theta, phi, dist, tx, ty, turn;
  };
  const P ps[] = {
      {0, 0, 0.9, 0, 0, 0},        {8, 0, 1.0, 25, 0, 10},        {8, 90, 0.8, 0, 25, -10},
      {8, 180, 1.1, -25, 0, 20},   {8, 270, 0.9, 0, -25, -20},    {12, 45, 1.2, 15, 15, 30},
      {12, 135, 0.85, -15, 20, 5}, {12, 225, 1.0, 20, -15, 0},    {10, 315, 1.3, -20, -20, -30},
      {15, 0, 0.9, 35, 0, 10},     {12, 90, 1.1, 0, 35, -10},     {15, 180, 1.0, -35, 0, 20},
      {12, 270, 1.1, 0, -35, -20}, {18, 45, 0.8, 25, 25, 30},     {15, 160, 1.0, -25, 25, 5},
      {15, 200, 1.1, 25, -25, 0},  {15, 340, 1.0, -25, -25, -30}, {0, 0, 0.7, 0, 0, 45},
      {20, 20, 1.1, 10, 30, -45},  {5, 60, 0.75, 30, 10, 15},
  };
  std::vector<geometry::Pose> out;
  for (const P& p : ps) {
    out.push_back(
        board_pose(board, rad(p.theta), rad(p.phi), p.dist, rad(p.tx), rad(p.ty), rad(p.turn)));
  }
  return out;
}

cv::Mat blank_image(int width, int height, std::uint64_t seed) {
  cv::Mat img(height, width, CV_8UC1);
  cv::RNG rng(seed);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      img.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(kBackground + rng.gaussian(4));
    }
  }
  return img;
}

}  // namespace vireo::calibrate::test
