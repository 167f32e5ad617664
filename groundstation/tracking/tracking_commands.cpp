#include "tracking/tracking_commands.h"

#include "protocol/codec.h"

namespace vireo::gstracking {

TrackingCommand select_command(const protocol::SelectTemplate& s) {
  return {protocol::CommandKind::select_template, protocol::encode_struct(s),
          QStringLiteral("select_template %1 frame %2: %3,%4 %5x%6 px")
              .arg(QString::fromStdString(s.camera))
              .arg(s.frame_sequence)
              .arg(s.x_px)
              .arg(s.y_px)
              .arg(s.width_px)
              .arg(s.height_px)};
}

TrackingCommand release_command() {
  return {protocol::CommandKind::release_template, {}, QStringLiteral("release_template")};
}

TrackingCommand heading_command(bool enabled) {
  protocol::SetHeadingControl body;
  body.enabled = enabled ? 1 : 0;
  return {protocol::CommandKind::set_heading_control, protocol::encode_struct(body),
          enabled ? QStringLiteral("set_heading_control on")
                  : QStringLiteral("set_heading_control off")};
}

}  // namespace vireo::gstracking
