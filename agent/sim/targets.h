/// @file
/// Targets for the tracking camera: static marks on the ground and vans driving closed or open
/// paths at constant speed. Path corners are rounded with 6 m arcs (less where sides are short), so
/// the heading turns continuously; a closed loop's arc length 0 is where the arc around the first
/// point ends, on the side toward the second point.
#pragma once

#include <string>
#include <vector>

#include "geometry/frames.h"

namespace vireo::sim {

enum class TargetKind { ground_mark, van };

/// A target's pose at one instant (converted to render::Target for the renderers).
struct TargetState {
  TargetKind kind = TargetKind::ground_mark;
  geometry::Vec3 world_p_m = geometry::Vec3::Zero();  ///< on the ground: z = 0
  double yaw_rad = 0;
};

struct TargetSpec {
  TargetKind kind = TargetKind::ground_mark;
  geometry::Vec3 world_p_m = geometry::Vec3::Zero();  ///< mark position, or unused for a van
  double yaw_rad = 0;
  std::vector<geometry::Vec3> path_m;  ///< van: the points it drives through (NED, z ignored)
  bool closed = true;                  ///< van: loop the path; otherwise drive back and forth
  double speed_mps = 4.0;
  double start_offset_m = 0;  ///< van: arc length at t = 0 (see the file comment)
};

/// A van's path, arc-length parameterised.
class VanPath {
 public:
  /// Precondition: at least 2 points.
  VanPath(const std::vector<geometry::Vec3>& points, bool closed);
  double length_m() const { return s_.back(); }
  /// Pose at arc length s (wrapped when closed, ping-pong when open).
  TargetState at(double s_m) const;

 private:
  std::vector<geometry::Vec3> dense_;
  std::vector<double> s_;
  bool closed_;
};

class Targets {
 public:
  explicit Targets(std::vector<TargetSpec> specs);
  std::vector<TargetState> at(double t_s) const;
  const std::vector<TargetSpec>& specs() const { return specs_; }

 private:
  std::vector<TargetSpec> specs_;
  std::vector<VanPath> paths_;  ///< one per spec (empty placeholder for marks)
};

std::string to_string(TargetKind k);

}  // namespace vireo::sim
