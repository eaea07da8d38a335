#include "socnav/rollout/engine.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include "socnav/core/error.h"
#include "socnav/expert/social_force_expert.h"
#include "ranks.h"

namespace socnav::rollout {
namespace {

/// Closest robot-pedestrian centre distance in a frame of agents.
double closest_pedestrian_m(const std::vector<sim::AgentState>& agents) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < agents.size(); ++i) d = std::min(d, (agents[i].position - agents[0].position).norm());
  return d;
}

double goal_distance_m(const sim::WorldState& state) { return (state.robot().goal - state.robot().position).norm(); }

/// A worker's own worlds, camera and policy copy.
class Worker {
 public:
  Worker(const std::vector<sim::WorldSpec>& specs, const sensors::SensorConfig& sensors, const Policy& policy)
      : observer_(sensors),
        perception_{sensors.camera.hfov_deg, sensors.camera.far_m},
        policy_(policy.clone()) {
    policy_->prepare_thread();
    for (const sim::WorldSpec& spec : specs) worlds_.emplace_back(spec);
  }

  EpisodeResult run(const EpisodeRequest& request, bool keep_steps, bool record_actions) {
    sim::World& world = worlds_.at(request.world);
    EpisodeResult result{request, {}, {}};
    policy_->begin_episode(request.seed);
    const bool sees = policy_->needs_observation();
    int contacts_before = 0;
    // called before every step; the state it sees is what the previous step led to
    auto controller = [&](const sim::World& w) {
      if (keep_steps && !result.steps.empty()) close_step(result.steps.back(), w.state(), contacts_before);
      contacts_before = w.state().collisions;
      if (sees) {
        observer_.update(w);
        observer_.observe(w, 0, seen_);
      } else {
        seen_.desired_force = sensors::desired_force_in_frame(w.state().robot());
      }
      const Decision d = policy_->act(seen_, w);
      if (record_actions) record_action(d, w, result.trajectory);
      if (keep_steps) {
        result.steps.push_back({seen_, d});
        result.steps.back().goal_distance_m = goal_distance_m(w.state());
      }
      return d.command;
    };
    sim::run_episode(world, request.seed, controller, &result.trajectory);
    if (keep_steps && !result.steps.empty()) close_step(result.steps.back(), world.state(), contacts_before);
    return result;
  }

 private:
  void record_action(const Decision& d, const sim::World& w, sim::Trajectory& trajectory) const {
    trajectory.actions.push_back({d.action[0], d.action[1]});
    const Vec2 label = expert_.label(w, 0, perception_).action;
    trajectory.expert_actions.push_back({label.x(), label.y()});
  }

  static void close_step(StepRecord& step, const sim::WorldState& after, int contacts_before) {
    step.min_dist_m = closest_pedestrian_m(after.agents);
    step.progress_m = step.goal_distance_m - goal_distance_m(after);
    step.collision = after.collisions > contacts_before || after.in_contact;
    step.done = after.done();
    step.absorbing = after.outcome == sim::EpisodeOutcome::ReachedGoal || sim::is_collision(after.outcome);
  }

  std::vector<sim::World> worlds_;
  sensors::ObservationBuilder observer_;
  expert::SocialForceExpert expert_;
  expert::Perception perception_;
  std::unique_ptr<Policy> policy_;
  sensors::Observation seen_;
};

void check_input_size(const Policy& policy, const sensors::SensorConfig& sensors) {
  const int w = policy.input_width(), h = policy.input_height();
  if (w == 0 && h == 0) return;
  if (w != sensors.camera.width_px || h != sensors.camera.height_px) {
    throw Error("policy '" + policy.name() + "' was built for " + std::to_string(w) + " x " + std::to_string(h) +
                " depth frames but the camera renders " + std::to_string(sensors.camera.width_px) + " x " +
                std::to_string(sensors.camera.height_px) + ": use the sensor config it was trained with");
  }
}

std::vector<EpisodeResult> run_here(const std::vector<sim::WorldSpec>& worlds, const sensors::SensorConfig& sensors,
                                    const Policy& policy, const std::vector<EpisodeRequest>& requests,
                                    const RolloutOptions& options) {
  std::vector<EpisodeResult> results(requests.size());
  std::vector<bool> finished(requests.size(), false);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // guards `done`, `error` and the progress callback
  std::size_t done = 0;
  std::exception_ptr error;
  auto work = [&] {
    try {
      Worker worker(worlds, sensors, policy);
      for (std::size_t i = next++; i < requests.size() && !stop; i = next++) {
        results[i] = worker.run(requests[i], options.keep_steps, options.record_actions);
        const std::lock_guard<std::mutex> lock(mutex);
        finished[i] = true;
        ++done;
        if (options.on_progress) options.on_progress(done, requests.size());
        if (options.should_stop && options.should_stop()) stop = true;
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  const int threads = std::max(1, std::min<int>(options.threads, int(requests.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (stop) {
    std::vector<EpisodeResult> kept;
    for (std::size_t i = 0; i < results.size(); ++i) {
      if (finished[i]) kept.push_back(std::move(results[i]));
    }
    return kept;
  }
  return results;
}

}  // namespace

std::vector<EpisodeResult> run_rollouts(const std::vector<sim::WorldSpec>& worlds, const sensors::SensorConfig& sensors,
                                        const Policy& policy, const std::vector<EpisodeRequest>& requests,
                                        const RolloutOptions& options) {
  check_input_size(policy, sensors);
  for (const EpisodeRequest& r : requests) {
    if (r.world >= worlds.size())
      throw Error("rollout request for world " + std::to_string(r.world) + " of " + std::to_string(worlds.size()));
  }
  const dist::Communicator* ranks = options.ranks;
  if (ranks == nullptr || ranks->size() == 1) return run_here(worlds, sensors, policy, requests, options);
  const std::size_t size = std::size_t(ranks->size()), rank = std::size_t(ranks->rank());
  std::vector<EpisodeRequest> mine;
  for (std::size_t i = rank; i < requests.size(); i += size) mine.push_back(requests[i]);
  const std::vector<EpisodeResult> done = run_here(worlds, sensors, policy, mine, options);
  if (ranks->any(done.size() < mine.size())) return {};
  const dist::Bytes packed = pack_results(done);
  const std::vector<dist::Bytes> blocks =
      options.results_on_every_rank ? ranks->all_gather(packed) : ranks->gather(packed);
  if (blocks.empty()) return {};
  std::vector<EpisodeResult> results(requests.size());
  for (std::size_t q = 0; q < size; ++q) {
    std::vector<EpisodeResult> theirs = unpack_results(blocks[q]);
    for (std::size_t k = 0; k < theirs.size(); ++k) results.at(q + k * size) = std::move(theirs[k]);
  }
  return results;
}

}  // namespace socnav::rollout
