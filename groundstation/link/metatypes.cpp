#include "link/metatypes.h"

namespace vireo::gslink {

void register_link_metatypes() {
  qRegisterMetaType<vireo::gslink::LinkSnapshot>("vireo::gslink::LinkSnapshot");
  qRegisterMetaType<vireo::gslink::CommandReport>("vireo::gslink::CommandReport");
  qRegisterMetaType<vireo::protocol::AgentHealth>("vireo::protocol::AgentHealth");
  qRegisterMetaType<vireo::protocol::VehicleState>("vireo::protocol::VehicleState");
  qRegisterMetaType<vireo::protocol::SetThumbnails>("vireo::protocol::SetThumbnails");
  qRegisterMetaType<vireo::gslink::ThumbnailFrame>("vireo::gslink::ThumbnailFrame");
  qRegisterMetaType<vireo::protocol::AttitudeEstimate>("vireo::protocol::AttitudeEstimate");
  qRegisterMetaType<vireo::protocol::StereoEstimate>("vireo::protocol::StereoEstimate");
  qRegisterMetaType<vireo::protocol::TrackingState>("vireo::protocol::TrackingState");
  qRegisterMetaType<vireo::protocol::RecordingStatus>("vireo::protocol::RecordingStatus");
  qRegisterMetaType<vireo::protocol::ProbationStatus>("vireo::protocol::ProbationStatus");
  qRegisterMetaType<vireo::protocol::ControllerFile>("vireo::protocol::ControllerFile");
  qRegisterMetaType<vireo::protocol::SetController>("vireo::protocol::SetController");
}

}  // namespace vireo::gslink
