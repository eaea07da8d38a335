#pragma once
/// @file
/// What a crowd looks like, recorded and simulated: the recorded people replayed, and the
/// same people as socnav's pedestrians, started as recorded and left to walk on their own
/// (`socnav crowds compare`).

#include <cstddef>
#include <vector>

#include "socnav/crowds/statistics.h"
#include "socnav/sim/config.h"
#include "socnav/sim/types.h"

namespace socnav::crowds {

/// How fast people walk and how close they come, over person-frames (every person on
/// stage in every sampled frame).
struct CrowdShape {
  std::size_t person_frames = 0;
  Spread speed_mps;
  /// Centre distance to the nearest other person on stage, over the person-frames that have one.
  Spread nearest_m;
  /// Person-frames whose nearest body gap (centre distance less both radii) is below
  /// `kNearContactM`, over the person-frames that have a neighbour.
  double near_contact_rate = 0;
};

/// A near contact: bodies closer than this, metres.
inline constexpr double kNearContactM = 0.1;

/// The shape of `frames` (each the agents of one moment; the robot, agents[0], and anyone
/// offstage are left out), every body of `radius_m`.
CrowdShape shape_of(const std::vector<std::vector<sim::AgentState>>& frames, double radius_m);

struct FreeRun {
  CrowdShape recorded, simulated;
};

/// The whole recording, sampled every annotation period (0.4 s): its people replayed along
/// their paths (`recorded`), and as reactive pedestrians of `sim` (`simulated`: entering as
/// recorded, walking toward their paths' waypoints among each other, no robot), both as a
/// real-crowd scenario's world holds them (sim::RecordedCrowdSpec, bodies of `radius_m`).
FreeRun free_run(const sim::Recording& recording, const sim::SimConfig& sim, double radius_m);

}  // namespace socnav::crowds
