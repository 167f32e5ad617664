/// @file
/// Every visitable struct of the link schema, for typed tests that must cover each one (the
/// codec's round trips, the flight log's JSON). A struct added to protocol/schema.h goes here.
#pragma once

#include <gtest/gtest.h>

#include "protocol/schema.h"

namespace vireo::protocol::testing {

using AllStructs =
    ::testing::Types<Heartbeat, AgentHealth, Command, CommandAck, Chunk, VehicleState, LoopStat,
                     ReasonCount, LinkCounters, SetHealthRate, CameraDesc, SetThumbnails,
                     ControllerStatus, RecordingStatus, SetController, RollbackController,
                     StateEstimate, ThumbnailInfo, TrackingState, PixelPoint, AttitudeEstimate,
                     StereoEstimate, SelectTemplate, SetHeadingControl, GetController, HeldVersion,
                     ControllerFileInfo, ProbationStatus>;

}  // namespace vireo::protocol::testing
