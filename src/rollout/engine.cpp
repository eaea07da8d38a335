#include "socnav/rollout/engine.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <limits>
#include <map>
#include <memory>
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

/// One request of a chunk, with its place in the whole list.
struct Indexed {
  std::size_t index = 0;
  EpisodeRequest request;
};

/// An episode in a worker's block: its world (one per scenario, made on first use), camera
/// and what is recorded of it.
struct Slot {
  std::vector<std::unique_ptr<sim::World>> worlds;
  std::unique_ptr<sensors::ObservationBuilder> observer;
  sensors::Observation seen;
  sim::World* world = nullptr;
  std::size_t index = 0;
  EpisodeResult result;
  int contacts_before = 0;
};

/// A worker's block of slots, expert and policy copy: it runs chunks of requests, every
/// live episode of the block one step at a time, all decided in one `act_batch`.
class Worker {
 public:
  Worker(const std::vector<sim::WorldSpec>& specs, const sensors::SensorConfig& sensors, const Policy& policy,
         const RolloutOptions& options)
      : specs_(specs),
        sensors_(sensors),
        options_(options),
        perception_{sensors.camera.hfov_deg, sensors.camera.far_m},
        policy_(policy.clone()),
        sees_(policy_->needs_observation()) {
    policy_->prepare_thread();
  }

  /// Runs `chunk`, handing each finished episode to `finished`; once `stop` holds, the
  /// episodes running are left out with those not started (a stopped run's results are
  /// incomplete, which its caller reads as the stop).
  template <typename Finished, typename Stop>
  void run(const std::vector<Indexed>& chunk, Finished&& finished, Stop&& stop) {
    const std::size_t block = policy_->batches() ? std::size_t(std::max(1, options_.block_episodes)) : 1;
    const std::size_t width = std::min(chunk.size(), block);
    if (slots_.size() < width) slots_.resize(width);
    std::vector<std::size_t> live;
    std::size_t next = 0;
    for (std::size_t k = 0; k < width; ++k) {
      start(k, chunk[next++]);
      live.push_back(k);
    }
    while (!live.empty() && !stop()) {
      decide(live);
      still_.clear();
      for (std::size_t i = 0; i < live.size(); ++i) {
        Slot& slot = slots_[live[i]];
        const sim::WorldState& after = sim::advance_episode(*slot.world, decisions_[i].command, &slot.result.trajectory);
        if (!after.done()) {
          still_.push_back(live[i]);
          continue;
        }
        if (stop()) break;
        if (options_.keep_steps && !slot.result.steps.empty()) {
          close_step(slot.result.steps.back(), after, slot.contacts_before);
        }
        finished(slot.index, std::move(slot.result));
        if (next < chunk.size()) {
          start(live[i], chunk[next++]);
          still_.push_back(live[i]);
        }
      }
      live.swap(still_);
    }
  }

 private:
  void start(std::size_t k, const Indexed& item) {
    Slot& slot = slots_[k];
    if (slot.worlds.empty()) slot.worlds.resize(specs_.size());
    if (!slot.observer) slot.observer = std::make_unique<sensors::ObservationBuilder>(sensors_);
    std::unique_ptr<sim::World>& world = slot.worlds.at(item.request.world);
    if (!world) world = std::make_unique<sim::World>(specs_[item.request.world]);
    slot.world = world.get();
    slot.index = item.index;
    slot.result = EpisodeResult{item.request, {}, {}};
    slot.contacts_before = 0;
    policy_->begin_slot(k, item.request.seed);
    sim::start_episode(*slot.world, item.request.seed, &slot.result.trajectory);
  }

  /// Observes every live slot's world and decides for all of them; before that, closes
  /// each one's previous step, whose outcome its state now shows.
  void decide(const std::vector<std::size_t>& live) {
    observations_.clear();
    worlds_.clear();
    for (const std::size_t k : live) {
      Slot& slot = slots_[k];
      const sim::World& w = *slot.world;
      if (options_.keep_steps && !slot.result.steps.empty()) {
        close_step(slot.result.steps.back(), w.state(), slot.contacts_before);
      }
      slot.contacts_before = w.state().collisions;
      if (sees_) {
        slot.observer->update(w);
        slot.observer->observe(w, 0, slot.seen);
      } else {
        slot.seen.desired_force = sensors::desired_force_in_frame(w.state().robot());
      }
      observations_.push_back(&slot.seen);
      worlds_.push_back(&w);
    }
    policy_->act_batch(live, observations_, worlds_, decisions_);
    for (std::size_t i = 0; i < live.size(); ++i) {
      Slot& slot = slots_[live[i]];
      const Decision& d = decisions_[i];
      if (options_.record_actions) record_action(d, *slot.world, slot.result.trajectory);
      if (options_.keep_steps) {
        StepRecord& step = slot.result.steps.emplace_back();
        step.observation = slot.seen;
        step.decision = d;
        step.goal_distance_m = goal_distance_m(slot.world->state());
        step.image_features = policy_->image_features(i);
      }
    }
  }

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

  const std::vector<sim::WorldSpec>& specs_;
  const sensors::SensorConfig& sensors_;
  const RolloutOptions& options_;
  expert::SocialForceExpert expert_;
  expert::Perception perception_;
  std::unique_ptr<Policy> policy_;
  const bool sees_;
  std::vector<Slot> slots_;
  /// The slots that go on after a step (kept between steps, as the buffers below).
  std::vector<std::size_t> still_;
  std::vector<const sensors::Observation*> observations_;
  std::vector<const sim::World*> worlds_;
  std::vector<Decision> decisions_;
};

/// The chunks of `requests`: `size` consecutive ones each (the last may be shorter).
std::vector<std::vector<Indexed>> chunks_of(const std::vector<EpisodeRequest>& requests, std::size_t size) {
  std::vector<std::vector<Indexed>> chunks;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    if (i % size == 0) chunks.emplace_back();
    chunks.back().push_back({i, requests[i]});
  }
  return chunks;
}

std::size_t chunk_size(const RolloutOptions& o) {
  return std::size_t(std::max(1, o.block_episodes)) * std::size_t(std::max(1, o.chunk_blocks));
}

void check_input_size(const Policy& policy, const sensors::SensorConfig& sensors) {
  const int w = policy.input_width(), h = policy.input_height();
  if (w == 0 && h == 0) return;
  if (w != sensors.camera.width_px || h != sensors.camera.height_px) {
    throw Error("policy '" + policy.name() + "' was built for " + std::to_string(w) + " x " + std::to_string(h) +
                " depth frames but the camera renders " + std::to_string(sensors.camera.width_px) + " x " +
                std::to_string(sensors.camera.height_px) + ": use the sensor config it was trained with");
  }
}

/// Runs `chunks` on this process's worker threads; results in the chunks' order, or, when
/// stopped, only those that finished.
std::vector<EpisodeResult> run_here(const std::vector<sim::WorldSpec>& worlds, const sensors::SensorConfig& sensors,
                                    const Policy& policy, const std::vector<std::vector<Indexed>>& chunks,
                                    const RolloutOptions& options) {
  // each result's place: the order of the chunks, then of the requests within them
  std::map<std::size_t, std::size_t> place;
  for (const auto& chunk : chunks) {
    for (const Indexed& item : chunk) place.emplace(item.index, place.size());
  }
  const std::size_t total = place.size();
  std::vector<EpisodeResult> results(total);
  std::vector<bool> finished(total, false);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // guards `done`, `error` and the progress callback
  std::size_t done = 0;
  std::exception_ptr error;
  auto work = [&] {
    try {
      Worker worker(worlds, sensors, policy, options);
      for (std::size_t c = next++; c < chunks.size() && !stop; c = next++) {
        worker.run(
            chunks[c],
            [&](std::size_t index, EpisodeResult&& result) {
              const std::size_t at = place.at(index);
              results[at] = std::move(result);
              const std::lock_guard<std::mutex> lock(mutex);
              finished[at] = true;
              ++done;
              if (options.on_progress) options.on_progress(done, total);
              if (options.should_stop && options.should_stop()) stop = true;
            },
            [&] {
              // polled every step of the block, as between episodes before blocks
              if (!stop && options.should_stop) {
                const std::lock_guard<std::mutex> lock(mutex);
                if (options.should_stop()) stop = true;
              }
              return bool(stop);
            });
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  const int threads = std::max(1, std::min<int>(options.threads, int(chunks.size())));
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

/// The chunks rank `rank` of `size` runs: every size-th, from its own.
std::vector<std::vector<Indexed>> chunks_of_rank(const std::vector<std::vector<Indexed>>& chunks, std::size_t rank,
                                                 std::size_t size) {
  std::vector<std::vector<Indexed>> mine;
  for (std::size_t c = rank; c < chunks.size(); c += size) mine.push_back(chunks[c]);
  return mine;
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
  const std::vector<std::vector<Indexed>> chunks = chunks_of(requests, chunk_size(options));
  const dist::Communicator* ranks = options.ranks;
  if (ranks == nullptr || ranks->size() == 1) return run_here(worlds, sensors, policy, chunks, options);
  const std::size_t size = std::size_t(ranks->size()), rank = std::size_t(ranks->rank());
  const std::vector<std::vector<Indexed>> mine = chunks_of_rank(chunks, rank, size);
  std::size_t mine_total = 0;
  for (const auto& c : mine) mine_total += c.size();
  const std::vector<EpisodeResult> done = run_here(worlds, sensors, policy, mine, options);
  if (ranks->any(done.size() < mine_total)) return {};
  const dist::Bytes packed = pack_results(done);
  const std::vector<dist::Bytes> blocks =
      options.results_on_every_rank ? ranks->all_gather(packed) : ranks->gather(packed);
  if (blocks.empty()) return {};
  std::vector<EpisodeResult> results(requests.size());
  for (std::size_t q = 0; q < size; ++q) {
    std::vector<EpisodeResult> theirs = unpack_results(blocks[q]);
    std::size_t k = 0;
    for (const auto& chunk : chunks_of_rank(chunks, q, size)) {
      for (const Indexed& item : chunk) results.at(item.index) = std::move(theirs.at(k++));
    }
  }
  return results;
}

}  // namespace socnav::rollout
