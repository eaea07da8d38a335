// Scenarios whose people come from a recording: who is in the window, where they enter
// and leave, replay along the recorded path, reactive walkers, and the config's errors.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "error_of.h"
#include "socnav/sim/episode.h"
#include "socnav/sim/world.h"

namespace socnav::sim {
namespace {

const ConfigPaths kPaths{SOCNAV_CONFIGS_DIR};

/// A recording file (frame id x y, ten frame numbers per 0.4 s annotation) in the
/// temporary folder, removed with the object.
class RecordingFile {
 public:
  explicit RecordingFile(const std::string& rows)
      : path_((std::filesystem::temp_directory_path() /
               ("socnav_crowd_" + std::to_string(getpid()) + "_" + std::to_string(next_++) + ".txt"))
                  .string()) {
    std::ofstream(path_) << rows;
  }
  ~RecordingFile() { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  static inline int next_ = 0;
  std::string path_;
};

/// Rows of person `id` walking from `from` by `step` per annotation, for `points` annotations
/// from `first_frame` on.
std::string walk(int id, long first_frame, int points, const Vec2& from, const Vec2& step) {
  std::string rows;
  for (int k = 0; k < points; ++k) {
    const Vec2 p = from + double(k) * step;
    rows += std::to_string(first_frame + 10 * k) + " " + std::to_string(id) + " " + std::to_string(p.x()) + " " +
            std::to_string(p.y()) + "\n";
  }
  return rows;
}

/// A world on an open floor with the robot standing at `robot` and the recording's people.
World crowd_world(const RecordingFile& file, const std::string& crowd_keys, const Vec2& robot = Vec2(0, 50),
                  double timeout_s = 10.0) {
  const std::string yaml =
      "name: crowd\ndescription: test\ntimeout_s: " + std::to_string(timeout_s) +
      "\nlayout:\n  walls: []\nrobot:\n  platform: sim_agent\n  start: {x: " + std::to_string(robot.x()) +
      ", y: " + std::to_string(robot.y()) + "}\n  goal: {x: 1000, y: 1000}\ncrowd:\n  recording: " + file.path() +
      "\n" + crowd_keys + "test_seeds: [1]\n";
  WorldSpec spec;
  spec.scenario = parse_scenario(ConfigNode::parse(yaml, "crowd.yaml"));
  spec.sim = load_sim_config(kPaths.sim("paper"));
  spec.platform = load_platform(kPaths.platform("sim_agent"));
  return World(spec);
}

// one walker at 1 m/s along x from t = 0 to 1.6 s, one along y from 0.8 s to 2.4 s
const std::string kTwoWalkers = walk(1, 0, 5, Vec2(0, 0), Vec2(0.4, 0)) + walk(2, 20, 5, Vec2(5, 5), Vec2(0, 0.4));

TEST(RecordedCrowd, ReplayedPeopleFollowTheirRecordedPathsBetweenTheirFirstAndLastAnnotation) {
  const RecordingFile file(kTwoWalkers);
  World world = crowd_world(file, "  mode: replay\n  window_start_s: 0\n");
  ASSERT_EQ(world.state().agents.size(), 3u) << "the robot and two recorded people";
  world.reset(1);
  const auto near_edge = [](double t) {
    return std::abs(t - 0.8) < 1e-6 || std::abs(t - 1.6) < 1e-6 || std::abs(t - 2.4) < 1e-6;
  };
  for (int k = 1; k <= 30; ++k) {
    const WorldState& s = world.step(VelocityCommand{});
    const double t = s.t_s;
    // at an annotation's own time, which side of it the summed steps land is rounding
    if (near_edge(t)) continue;
    const AgentState& first = s.agents[1];
    const AgentState& second = s.agents[2];
    if (t < 1.6) {
      EXPECT_NEAR(first.position.x(), t, 1e-9) << "t = " << t;
      EXPECT_NEAR(first.position.y(), 0.0, 1e-9);
      EXPECT_NEAR(first.velocity.x(), 1.0, 1e-9);
    } else {
      EXPECT_TRUE(offstage(first)) << "left after the last annotation, t = " << t;
    }
    if (t < 0.8 || t > 2.4) {
      EXPECT_TRUE(offstage(second)) << "t = " << t;
    } else {
      EXPECT_NEAR(second.position.x(), 5.0, 1e-9) << "t = " << t;
      EXPECT_NEAR(second.position.y(), 5.0 + (t - 0.8), 1e-9) << "t = " << t;
    }
  }
}

TEST(RecordedCrowd, TheTransformRotatesThenShiftsTheRecording) {
  const RecordingFile file(kTwoWalkers);
  World world = crowd_world(file, "  mode: replay\n  window_start_s: 0\n  rotate_deg: 90\n  translate_m: [10, 0]\n");
  world.reset(1);
  const WorldState& s = world.step(VelocityCommand{});
  // (0.1, 0) turned a quarter left is (0, 0.1), then 10 m along x
  EXPECT_NEAR(s.agents[1].position.x(), 10.0, 1e-9);
  EXPECT_NEAR(s.agents[1].position.y(), 0.1, 1e-9);
  EXPECT_NEAR(s.agents[1].velocity.y(), 1.0, 1e-9);
}

TEST(RecordedCrowd, TheWindowStartShiftsTheRecordingsClock) {
  const RecordingFile file(kTwoWalkers);
  World world = crowd_world(file, "  mode: replay\n  window_start_s: 1.0\n");
  const WorldState& s = world.reset(1);
  EXPECT_NEAR(s.agents[1].position.x(), 1.0, 1e-9) << "1 s into the first walk";
  EXPECT_NEAR(s.agents[2].position.y(), 5.2, 1e-9) << "0.2 s into the second";
}

TEST(RecordedCrowd, TheWorldHoldsAsManyPeopleAsTheFullestWindowAndNoMore) {
  // A from 0 to 2 s, B from 10 to 12 s, C from 11 to 13 s; windows of 3 s
  const RecordingFile file(walk(1, 0, 6, Vec2(0, 0), Vec2(0.4, 0)) + walk(2, 250, 6, Vec2(0, 5), Vec2(0.4, 0)) +
                           walk(3, 275, 6, Vec2(0, 9), Vec2(0.4, 0)));
  // a window starting at 8 s or later holds B and C; before 7 s one person at most
  EXPECT_EQ(crowd_world(file, "  mode: replay\n  window_start_s: [0, 9.5]\n", Vec2(0, 50), 3.0).state().agents.size(),
            3u);
  EXPECT_EQ(crowd_world(file, "  mode: replay\n  window_start_s: [0, 6.5]\n", Vec2(0, 50), 3.0).state().agents.size(),
            2u);
  World early = crowd_world(file, "  mode: replay\n  window_start_s: 0\n", Vec2(0, 50), 3.0);
  const WorldState& s = early.reset(1);
  EXPECT_FALSE(offstage(s.agents[1])) << "A is in the window from its start";
}

TEST(RecordedCrowd, TheRobotNeverStartsInsideSomeoneWhateverTheSeed) {
  // someone stands on the robot's start for the first 4 s of a 10 s recording
  const RecordingFile file(walk(1, 0, 11, Vec2(0, 0), Vec2(0, 0)) + walk(2, 0, 26, Vec2(20, 0), Vec2(0.1, 0)));
  World world = crowd_world(file, "  mode: replay\n  window_start_s: [0, 9]\n", Vec2(0, 0), 5.0);
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    world.reset(seed);
    EXPECT_NO_THROW(require_valid_start(world, seed)) << "seed " << seed;
  }
}

TEST(RecordedCrowd, AReactiveWalkerGivesWayToTheRobotThenLeavesAtTheEndOfTheirPath) {
  // 8 m along x at 1 m/s; the robot stands 0.6 m beside the path's middle
  const RecordingFile file(walk(1, 0, 21, Vec2(0, 0), Vec2(0.4, 0)));
  const Vec2 robot(4.0, 0.6);
  const auto run = [&](const std::string& mode, double& closest_m, double& left_at_s) {
    World world = crowd_world(file, "  mode: " + mode + "\n  window_start_s: 0\n", robot, 20.0);
    world.reset(1);
    closest_m = 1e9, left_at_s = -1.0;
    for (int k = 0; k < 200 && left_at_s < 0.0; ++k) {
      const WorldState& s = world.step(VelocityCommand{});
      const AgentState& walker = s.agents[1];
      if (offstage(walker)) {
        left_at_s = s.t_s;
      } else {
        closest_m = std::min(closest_m, (walker.position - robot).norm());
        EXPECT_LE(walker.velocity.norm(), 1.0 + 1e-9) << "at most the recorded (median) speed";
      }
    }
  };
  double replay_closest = 0, replay_left = 0, reactive_closest = 0, reactive_left = 0;
  run("replay", replay_closest, replay_left);
  run("reactive", reactive_closest, reactive_left);
  EXPECT_NEAR(replay_closest, 0.6, 1e-9) << "the recorded path passes 0.6 m from the robot";
  EXPECT_GT(reactive_closest, 0.7) << "the reactive walker keeps farther from the robot";
  EXPECT_GT(replay_left, 8.0 - 1e-9);
  EXPECT_GT(reactive_left, 7.0) << "it walks to the end of its path before leaving";
  EXPECT_LT(reactive_left, 12.0);
}

TEST(RecordedCrowd, TheRealCrowdScenariosRunTheSameForTheSameSeed) {
  for (const std::string name : {"crowd_zara1", "crowd_univ_replay"}) {
    World a(load_world_spec(kPaths, name)), b(load_world_spec(kPaths, name));
    a.reset(5), b.reset(5);
    for (int k = 0; k < 50; ++k) a.step({0.8, 0.1}), b.step({0.8, 0.1});
    for (std::size_t i = 0; i < a.state().agents.size(); ++i) {
      EXPECT_EQ(a.state().agents[i].position, b.state().agents[i].position) << name << " agent " << i;
    }
  }
}

TEST(RecordedCrowd, BadCrowdBlocksNameTheFileAndTheKey) {
  const RecordingFile file(kTwoWalkers);
  using socnav::testing::error_of;
  const auto error = [&](const std::string& keys, const std::string& recording) {
    return error_of([&] {
      parse_scenario(
          ConfigNode::parse("name: crowd\ndescription: d\ntimeout_s: 5\nlayout:\n  walls: []\nrobot:\n"
                            "  platform: sim_agent\n  start: {x: 0, y: 0}\n  goal: {x: 5, y: 0}\n"
                            "crowd:\n  recording: " +
                                recording + "\n" + keys + "test_seeds: [1]\n",
                            "crowd.yaml"));
    });
  };
  EXPECT_NE(error("  mode: replay\n  window_start_s: 0\n", "/no/such.txt").find("crowd.yaml: crowd.recording"),
            std::string::npos);
  EXPECT_NE(error("  mode: walk\n  window_start_s: 0\n", file.path()).find("crowd.mode"), std::string::npos);
  // the recording lasts 2.4 s
  const std::string late = error("  mode: replay\n  window_start_s: [0, 3]\n", file.path());
  EXPECT_NE(late.find("crowd.window_start_s must end within the recording's 2.4 s"), std::string::npos) << late;
  EXPECT_NE(error("  mode: replay\n  window_start_s: 0\n  radius: 1\n", file.path()).find("radius"), std::string::npos);
}

}  // namespace
}  // namespace socnav::sim
