#pragma once
// Bodies that never overlap: after each substep's motion, pedestrians the world moves are
// pushed out of each other, the robot, recorded people on a replayed path, walls and
// static obstacles, a few sweeps over every contact (position-based, as crowd simulators
// resolve contacts when Helbing, Farkas and Vicsek's stiff body force would need far
// smaller steps than 0.1 s), and lose the part of their velocity that presses on.

#include <vector>

#include "neighbour_grid.h"
#include "socnav/sim/config.h"
#include "socnav/sim/obstacle.h"
#include "socnav/sim/types.h"

namespace socnav::sim {

/// What `separate_bodies` reuses from call to call, so that a step allocates nothing.
struct ContactScratch {
  std::vector<Body> bodies;
  NeighbourGrid grid;
};

/// `movable[i]` says whether agent i (i >= 1) may be pushed (the world's pedestrians and
/// reactive recorded people); replayed people stand firm, and so does the robot (agents[0]),
/// which pushes others only where `with_robot`. Offstage agents take no part. Does nothing
/// unless `contact.enabled`.
void separate_bodies(std::vector<AgentState>& agents, const std::vector<char>& movable, bool with_robot,
                     const std::vector<Segment>& walls, const ObstacleField& obstacles, const BodyContact& contact,
                     ContactScratch& scratch);

}  // namespace socnav::sim
