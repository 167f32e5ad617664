#include "tracking/selection.h"

#include <algorithm>
#include <cmath>

namespace vireo::gstracking {

base::Result<protocol::SelectTemplate, QString> make_selection(const protocol::ThumbnailInfo& info,
                                                               const QRectF& box_px) {
  const QRectF r = box_px.normalized();
  const auto clamp_round = [](double v, double hi) { return std::round(std::clamp(v, 0.0, hi)); };
  const double full_w = info.full_width, full_h = info.full_height;
  const double left = clamp_round(r.left(), full_w), right = clamp_round(r.right(), full_w);
  const double top = clamp_round(r.top(), full_h), bottom = clamp_round(r.bottom(), full_h);
  const double w = right - left, h = bottom - top;
  if (w < kMinBoxPx || h < kMinBoxPx) {
    return QStringLiteral("box %1x%2 px is too small, need at least %3x%3")
        .arg(w)
        .arg(h)
        .arg(kMinBoxPx);
  }
  protocol::SelectTemplate s;
  s.camera = info.camera;
  s.frame_sequence = info.frame_sequence;
  s.stamp_ns = info.stamp_ns;
  s.x_px = static_cast<float>(left);
  s.y_px = static_cast<float>(top);
  s.width_px = static_cast<float>(w);
  s.height_px = static_cast<float>(h);
  return s;
}

}  // namespace vireo::gstracking
