/// @file
/// The operator's dragged box turned into a select_template body: clamped to the frame, rounded
/// to whole full-resolution pixels, refused with a reason when it is too small. No widgets.
#pragma once

#include <QRectF>
#include <QString>

#include "base/result.h"
#include "protocol/schema.h"

namespace vireo::gstracking {

/// The camera the agent tracks with; selections on any other camera are refused.
inline constexpr const char* kTrackingCamera = "cam_track";
/// The tracker refuses smaller boxes (TrackerConfig::min_box_px); the GS does not send them.
inline constexpr int kMinBoxPx = 8;

/// `box_px`: the dragged rectangle in `info`'s full-resolution pixels (FrameMapping::toFrame,
/// continuous: pixel i covers [i, i+1)), corners in any order. The box is clamped to
/// [0, full_width] x [0, full_height] and its corners rounded to whole pixels (so the box covers
/// pixels x .. x+w-1, the tracker's convention). Returns the body naming `info`'s camera, frame
/// and stamp, or why not: "box 5x3 px is too small, need at least 8x8".
base::Result<protocol::SelectTemplate, QString> make_selection(const protocol::ThumbnailInfo& info,
                                                               const QRectF& box_px);

}  // namespace vireo::gstracking
