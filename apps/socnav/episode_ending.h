#pragma once
// What ended an episode, in words, for the commands that run the expert on a scenario of
// the user's own (scenarios --check, simulate).

#include <string>

#include "socnav/sim/episode.h"

namespace socnav::app {

/// What ended an episode that did not reach the goal, from its last frame: what the robot
/// touched, when and where, and how far the nearest obstacle was; or where it stood when
/// the time ran out. For an episode that reached its goal, just "reached_goal".
std::string describe_ending(const sim::Trajectory& trajectory, sim::EpisodeOutcome outcome);

}  // namespace socnav::app
