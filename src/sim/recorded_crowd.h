#pragma once
// The recorded people of a scenario's `crowd:` block inside a World: which of them a
// window holds, where they enter and leave, and how each moves (along the recording in
// replay mode, by the social force toward their path's waypoints in reactive mode).

#include <cstddef>
#include <vector>

#include "socnav/core/rng.h"
#include "socnav/sim/config.h"
#include "socnav/sim/social_force.h"
#include "socnav/sim/types.h"

namespace socnav::sim {

class RecordedCrowd {
 public:
  /// `window_s` is the episode's time limit; the crowd's agents are
  /// agents[first_agent, first_agent + slots()).
  RecordedCrowd(const RecordedCrowdSpec& spec, double window_s, std::size_t first_agent);

  /// The most people any window of the allowed starts holds: the World's agent slots.
  std::size_t slots() const { return slot_count_; }

  /// Draws the window's start and places whoever is annotated then; the others wait
  /// offstage. A start that would put someone on `robot` is drawn again (up to a few
  /// times), so that the robot never starts inside a person.
  void reset(Rng& rng, const AgentState& robot, std::vector<AgentState>& agents);

  /// Whether agent `index` is moved by the social force (a simulated pedestrian, or a
  /// recorded one on stage in reactive mode), not by the recording.
  bool force_driven(std::size_t index) const;
  /// Whether agent `index` is one of the recorded people.
  bool recorded(std::size_t index) const { return index >= first_agent_ && index < first_agent_ + slot_count_; }

  /// At episode time `t_s`, after the force-driven agents moved: replayed people take their
  /// recorded place, people enter and leave, reactive walkers move on to their next
  /// waypoint. An agent that enters or leaves gets its body moved with it, so that
  /// nothing sweeps between offstage and the scene.
  void advance(double t_s, double switch_radius_m, std::vector<AgentState>& agents, std::vector<Body>& bodies);

 private:
  enum class Stage { Unused, Waiting, OnStage, Left };
  struct Slot {
    const RecordedPerson* person = nullptr;
    Stage stage = Stage::Unused;
    std::vector<Vec2> waypoints;
    std::size_t next_waypoint = 0;
  };

  void assign_people();
  void enter(Slot& slot, std::size_t index, double recording_s, std::vector<AgentState>& agents) const;
  void advance_slot(Slot& slot, std::size_t index, double recording_s, double switch_radius_m,
                    std::vector<AgentState>& agents, std::vector<Body>& bodies) const;

  RecordedCrowdSpec spec_;
  double window_s_;
  std::size_t first_agent_;
  std::size_t slot_count_ = 0;
  double window_start_s_ = 0.0;
  std::vector<Slot> slots_;
};

}  // namespace socnav::sim
