/// @file
/// Metatype declarations for the values gstracking passes through (possibly queued) signals.
/// protocol::TrackingState is declared by link/metatypes.h.
#pragma once

#include <QMetaType>

#include "protocol/schema.h"

Q_DECLARE_METATYPE(vireo::protocol::SelectTemplate)

namespace vireo::gstracking {

/// Registers the types above with Qt's meta-object system. Idempotent; TrackingPanel calls it.
void register_tracking_metatypes();

}  // namespace vireo::gstracking
