/// @file
/// Metatype declarations for the values LinkWorker passes through queued signals.
#pragma once

#include <QMetaType>

#include "link/command_report.h"
#include "link/link_snapshot.h"
#include "link/thumbnail_frame.h"
#include "protocol/controller_file.h"
#include "protocol/schema.h"

Q_DECLARE_METATYPE(vireo::gslink::LinkSnapshot)
Q_DECLARE_METATYPE(vireo::gslink::CommandReport)
Q_DECLARE_METATYPE(vireo::protocol::AgentHealth)
Q_DECLARE_METATYPE(vireo::protocol::VehicleState)
Q_DECLARE_METATYPE(vireo::protocol::SetThumbnails)
Q_DECLARE_METATYPE(vireo::gslink::ThumbnailFrame)
Q_DECLARE_METATYPE(vireo::protocol::AttitudeEstimate)
Q_DECLARE_METATYPE(vireo::protocol::StereoEstimate)
Q_DECLARE_METATYPE(vireo::protocol::TrackingState)
Q_DECLARE_METATYPE(vireo::protocol::ProbationStatus)
Q_DECLARE_METATYPE(vireo::protocol::ControllerFile)
Q_DECLARE_METATYPE(vireo::protocol::SetController)

namespace vireo::gslink {

/// Registers the types above with Qt's meta-object system. Idempotent; LinkWorker calls it.
void register_link_metatypes();

}  // namespace vireo::gslink
