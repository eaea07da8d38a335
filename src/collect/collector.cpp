#include "socnav/collect/collector.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "socnav/core/clock.h"
#include "socnav/core/config.h"
#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/core/rng.h"
#include "socnav/core/version.h"
#include "socnav/data/dataset.h"
#include "socnav/dist/bytes.h"
#include "socnav/expert/social_force_expert.h"
#include "socnav/sensors/camera.h"
#include "socnav/sensors/observation.h"
#include "socnav/sim/episode.h"

namespace socnav::collect {

std::uint64_t episode_seed(const CollectConfig& c, const std::vector<sim::WorldSpec>& worlds, std::int64_t k) {
  std::uint64_t seed = Rng::derive(c.seed, std::uint64_t(k));
  // never train on an episode the evaluation will use
  const auto& test = worlds.at(std::size_t(k % std::int64_t(worlds.size()))).scenario.test_seeds;
  while (std::find(test.begin(), test.end(), seed) != test.end()) seed = Rng::derive(seed, 1);
  return seed;
}

namespace {

/// One planned episode: the k-th of the run, scenarios taken in turn.
struct Planned {
  std::int64_t k = 0;
  int scenario = 0;
  std::uint64_t seed = 0;
};

/// What every worker needs, loaded once.
struct Setup {
  std::vector<sim::WorldSpec> worlds;
  sensors::SensorConfig sensor;
  data::Attributes attributes;
};

Planned plan(const CollectConfig& c, const Setup& setup, std::int64_t k) {
  return {k, int(k % std::int64_t(c.scenarios.size())), episode_seed(c, setup.worlds, k)};
}

/// Which split an episode goes to, and how many of its pairs fit the quotas.
class Quotas {
 public:
  Quotas(const CollectConfig& c) : config_(c) {
    const std::int64_t s = std::int64_t(c.scenarios.size());
    const std::int64_t train = c.pairs - c.eval_pairs;
    for (std::int64_t i = 0; i < s; ++i) {
      train_left_.push_back(train / s + (i < train % s));
      eval_left_.push_back(c.eval_pairs / s + (i < c.eval_pairs % s));
    }
    train_done_.assign(std::size_t(s), 0);
    eval_done_.assign(std::size_t(s), 0);
  }

  struct Decision {
    data::Split split = data::Split::Train;
    std::int64_t take = 0;
  };

  Decision decide(const Planned& p, std::int64_t frames) const {
    const std::int64_t ordinal = p.k / std::int64_t(config_.scenarios.size());
    const bool prefer_eval = ordinal % config_.eval_every_episodes == config_.eval_every_episodes - 1;
    data::Split split = prefer_eval ? data::Split::Eval : data::Split::Train;
    if (left(p.scenario, split) == 0) split = prefer_eval ? data::Split::Train : data::Split::Eval;
    return {split, std::min(frames, left(p.scenario, split))};
  }

  void take(const Planned& p, const Decision& d) {
    auto& left = d.split == data::Split::Eval ? eval_left_ : train_left_;
    auto& done = d.split == data::Split::Eval ? eval_done_ : train_done_;
    left[p.scenario] -= d.take;
    done[p.scenario] += d.take;
  }

  bool full() const {
    for (std::size_t s = 0; s < train_left_.size(); ++s) {
      if (train_left_[s] > 0 || eval_left_[s] > 0) return false;
    }
    return true;
  }

  const std::vector<std::int64_t>& train_done() const { return train_done_; }
  const std::vector<std::int64_t>& eval_done() const { return eval_done_; }

 private:
  std::int64_t left(int scenario, data::Split split) const {
    return (split == data::Split::Eval ? eval_left_ : train_left_)[std::size_t(scenario)];
  }

  const CollectConfig& config_;
  std::vector<std::int64_t> train_left_, eval_left_, train_done_, eval_done_;
};

/// A worker's own simulators and camera.
// a label's action is a fraction of its agent's preferred speed: someone who stands still
// (a recorded person waiting at a tram stop) or all but (0.02 m/s) has none to speak of,
// and is never a perspective; the scenarios' own pedestrians walk at 0.5 m/s or more
constexpr double kWalkingSpeedMps = 0.3;

class Recorder {
 public:
  Recorder(const CollectConfig& c, const Setup& setup) : config_(c), setup_(setup), observer_(setup.sensor) {
    for (const sim::WorldSpec& spec : setup.worlds) worlds_.emplace_back(spec);
    perception_ = {setup.sensor.camera.hfov_deg, setup.sensor.camera.far_m};
  }

  /// The episode's recorded pairs; without `render` only their labels (to count them).
  std::vector<data::Sample> record(const Planned& p, bool render) {
    sim::World& world = worlds_[std::size_t(p.scenario)];
    world.reset(p.seed);
    // an episode over at step 0 records nothing, and a quota could never fill
    sim::require_valid_start(world, p.seed);
    const std::vector<std::size_t> who = recording_agents(world, p.seed);
    Rng noise(Rng::derive(p.seed, 0xda27));
    std::vector<data::Sample> samples;
    for (int step = 0; !world.state().done(); ++step) {
      if (step % config_.record_every_steps == 0) {
        if (render) observer_.update(world);
        for (std::size_t i = 0; i < who.size(); ++i) {
          // a recorded person who has left the scene has no camera in it
          if (sim::offstage(world.state().agents[who[i]])) continue;
          samples.push_back(frame(world, p, step, who[i], i, render));
        }
      }
      world.step(driven(world, noise));
    }
    return samples;
  }

 private:
  /// The expert's command, with DART's noise when configured (labels never see it).
  sim::VelocityCommand driven(const sim::World& world, Rng& noise) const {
    sim::VelocityCommand c = expert_.command(world);
    if (config_.expert_noise_std > 0.0) {
      const double sigma = config_.expert_noise_std * world.spec().platform.max_speed_mps;
      c.forward_mps += sigma * noise.normal();
      c.left_mps += sigma * noise.normal();
    }
    return c;
  }

  // the robot, and a seeded choice of the pedestrians who walk in the scene at the start
  std::vector<std::size_t> recording_agents(const sim::World& world, std::uint64_t seed) const {
    std::vector<std::size_t> pedestrians;
    for (std::size_t i = 1; i < world.state().agents.size(); ++i) {
      const sim::AgentState& a = world.state().agents[i];
      if (!sim::offstage(a) && a.preferred_speed_mps >= kWalkingSpeedMps) pedestrians.push_back(i);
    }
    Rng rng(Rng::derive(seed, 7));
    const std::size_t m = std::min(pedestrians.size(), std::size_t(config_.pedestrian_perspectives));
    for (std::size_t i = 0; i < m; ++i) std::swap(pedestrians[i], pedestrians[i + rng.below(pedestrians.size() - i)]);
    std::vector<std::size_t> who{0};
    who.insert(who.end(), pedestrians.begin(), pedestrians.begin() + long(m));
    return who;
  }

  data::Sample frame(const sim::World& world, const Planned& p, int step, std::size_t agent, std::size_t slot,
                     bool render) {
    const sim::AgentState& a = world.state().agents[agent];
    const expert::FrameLabels l = expert_.label(world, agent, perception_);
    data::Sample s;
    auto f2 = [](const Vec2& v) { return std::array<float, 2>{float(v.x()), float(v.y())}; };
    s.desired_force = sensors::desired_force_in_frame(a);
    s.social_force = f2(l.social_force);
    s.action = f2(l.action);
    s.velocity = f2(l.velocity);
    s.position = f2(a.position);
    s.heading = float(a.heading);
    s.scenario = p.scenario;
    s.episode = std::int32_t(p.k);
    s.step = step;
    s.perspective = agent == 0 ? data::Perspective::Robot : data::Perspective::Pedestrian;
    if (render) {
      Rng noise(Rng::derive(p.seed, 1000003ull + std::uint64_t(step) * 64 + slot));
      sensors::Observation seen;
      observer_.observe(world, agent, seen, &noise, &s.rgb);
      s.depth = std::move(seen.depth);
    }
    return s;
  }

  const CollectConfig& config_;
  const Setup& setup_;
  std::vector<sim::World> worlds_;
  sensors::ObservationBuilder observer_;
  expert::SocialForceExpert expert_;
  expert::Perception perception_;
};

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ",") + s;
  return out;
}

Setup load_setup(const CollectConfig& c, const sim::ConfigPaths& paths) {
  Setup setup;
  const std::string sensor_path = paths.resolve("sensors", c.sensor_config);
  setup.sensor = sensors::load_sensor_config(sensor_path);
  data::Attributes& at = setup.attributes;
  at["collect_config"] = c.source;
  at["scenario_names"] = join(c.scenarios);
  at["seed"] = std::to_string(c.seed);
  at["sim_config"] = read_file(paths.sim(c.sim_config));
  at["sensor_config"] = read_file(sensor_path);
  at["software"] = software_version();
  at["labels"] =
      "vectors in the recording agent's frame (x forward, y left); action = next social-force velocity / the "
      "agent's top speed; social_force before k_soc, from agents inside the camera's field of view and range";
  for (const std::string& name : c.scenarios) {
    setup.worlds.push_back(sim::load_world_spec(paths, name, c.sim_config, c.platform));
    at["scenario." + name] = read_file(paths.scenario(name));
    const std::string platform = setup.worlds.back().platform.name;
    at["platform." + platform] =
        read_file(paths.platform(c.platform.empty() ? setup.worlds.back().scenario.robot.platform : c.platform));
  }
  return setup;
}

/// Episodes recorded by worker threads, handed on in plan order: this rank's share of the
/// run, episodes first, first + stride, first + 2 stride, ...
class EpisodeQueue {
 public:
  EpisodeQueue(std::int64_t first, std::int64_t stride, std::int64_t window)
      : next_(first), wanted_(first), stride_(stride), window_(window) {}

  /// The next episode index to record, or -1 once stopped; waits while `window` episodes ahead.
  std::int64_t claim() {
    std::unique_lock<std::mutex> lock(mutex_);
    space_.wait(lock, [&] { return stopped_ || next_ < wanted_ + window_ * stride_; });
    if (stopped_) return -1;
    const std::int64_t k = next_;
    next_ += stride_;
    return k;
  }

  void put(std::int64_t k, std::vector<data::Sample> samples) {
    std::lock_guard<std::mutex> lock(mutex_);
    done_[k] = std::move(samples);
    ready_.notify_all();
  }

  void fail(std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = e;
    stopped_ = true;
    ready_.notify_all();
    space_.notify_all();
  }

  /// The samples of episode `wanted`, in order; rethrows a worker's error.
  std::vector<data::Sample> take() {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait(lock, [&] { return error_ || done_.count(wanted_); });
    if (error_) std::rethrow_exception(error_);
    std::vector<data::Sample> samples = std::move(done_[wanted_]);
    done_.erase(wanted_);
    wanted_ += stride_;
    space_.notify_all();
    return samples;
  }

  void stop() {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
    space_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::map<std::int64_t, std::vector<data::Sample>> done_;
  std::int64_t next_, wanted_, stride_, window_;
  bool stopped_ = false;
  std::exception_ptr error_;
};

/// Replays the plan over the episodes a partial file already holds; returns where to go on.
std::int64_t replay(const CollectConfig& c, const Setup& setup, const data::DatasetWriter& writer, Quotas& quotas,
                    CollectSummary& summary) {
  const std::vector<std::int32_t>& done = writer.completed_episodes();
  Recorder counter(c, setup);
  std::int64_t k = 0;
  for (std::size_t written = 0; written < done.size(); ++k) {
    const Planned p = plan(c, setup, k);
    const Quotas::Decision d = quotas.decide(p, std::int64_t(counter.record(p, false).size()));
    if (d.take == 0) continue;
    if (done[written] != k) {
      throw Error("the partial data set holds episode " + std::to_string(done[written]) + " where this configuration " +
                  "plans episode " + std::to_string(k) + ": it was made differently; delete it to start over");
    }
    quotas.take(p, d);
    summary.pairs += d.take;
    ++summary.episodes;
    ++written;
  }
  return k;
}

}  // namespace

namespace {

/// Worker threads recording episodes into `queue` until it stops; stopped and joined on
/// destruction, also when the writer throws.
class Workers {
 public:
  Workers(const CollectConfig& c, const Setup& setup, EpisodeQueue& queue, int threads) : queue_(queue) {
    for (int t = 0; t < threads; ++t) {
      threads_.emplace_back([&c, &setup, &queue] {
        try {
          Recorder recorder(c, setup);
          for (std::int64_t k = queue.claim(); k >= 0; k = queue.claim()) {
            queue.put(k, recorder.record(plan(c, setup, k), true));
          }
        } catch (...) {
          queue.fail(std::current_exception());
        }
      });
    }
  }
  ~Workers() {
    queue_.stop();
    for (auto& t : threads_) t.join();
  }

 private:
  EpisodeQueue& queue_;
  std::vector<std::thread> threads_;
};

/// `take` of `count` indices, spread evenly over the whole range: an episode that fills the
/// rest of a quota is thinned, never cut short, so its frames still cover the encounter.
std::vector<std::size_t> spread(std::int64_t count, std::int64_t take) {
  std::vector<std::size_t> picked;
  for (std::int64_t i = 0; i < take; ++i) picked.push_back(std::size_t((2 * i + 1) * count / (2 * take)));
  return picked;
}

/// An episode's recorded pairs on their way from a rank to rank 0 (the split is rank 0's choice).
void put_episode(dist::ByteWriter& w, std::int64_t k, const std::vector<data::Sample>& samples) {
  w.put(k);
  w.put<std::uint64_t>(samples.size());
  for (const data::Sample& s : samples) {
    w.put_vector(s.depth);
    w.put_vector(s.rgb);
    w.put(s.desired_force);
    w.put(s.social_force);
    w.put(s.action);
    w.put(s.velocity);
    w.put(s.position);
    w.put(s.heading);
    w.put(s.scenario);
    w.put(s.episode);
    w.put(s.step);
    w.put(s.perspective);
  }
}
std::vector<data::Sample> get_episode(dist::ByteReader& r, std::int64_t k) {
  if (r.get<std::int64_t>() != k) {
    throw Error("internal error: rank 0 expected episode " + std::to_string(k) + " from another rank and got another");
  }
  std::vector<data::Sample> samples(r.get<std::uint64_t>());
  for (data::Sample& s : samples) {
    s.depth = r.get_vector<float>();
    s.rgb = r.get_vector<std::uint8_t>();
    s.desired_force = r.get<std::array<float, 2>>();
    s.social_force = r.get<std::array<float, 2>>();
    s.action = r.get<std::array<float, 2>>();
    s.velocity = r.get<std::array<float, 2>>();
    s.position = r.get<std::array<float, 2>>();
    s.heading = r.get<float>();
    s.scenario = r.get<std::int32_t>();
    s.episode = r.get<std::int32_t>();
    s.step = r.get<std::int32_t>();
    s.perspective = r.get<data::Perspective>();
  }
  return samples;
}

/// Rank 0's account of the run, which every rank returns.
dist::Bytes pack_summary(const CollectSummary& s) {
  dist::ByteWriter w;
  w.put(s.complete);
  w.put(s.pairs);
  w.put(s.episodes);
  w.put_vector(s.train_pairs);
  w.put_vector(s.eval_pairs);
  return w.take();
}
void unpack_summary(const dist::Bytes& block, CollectSummary& s) {
  dist::ByteReader r(block);
  s.complete = r.get<bool>();
  s.pairs = r.get<std::int64_t>();
  s.episodes = r.get<std::int64_t>();
  s.train_pairs = r.get_vector<std::int64_t>();
  s.eval_pairs = r.get_vector<std::int64_t>();
}

template <class T>
T broadcast_value(const dist::Communicator& ranks, T value) {
  dist::ByteWriter w;
  w.put(value);
  const dist::Bytes block = ranks.broadcast(w.take());
  return dist::ByteReader(block).get<T>();
}

/// The writing side of a collection run (rank 0).
struct Writing {
  const CollectConfig& config;
  const Setup& setup;
  const CollectOptions& options;
  std::chrono::steady_clock::time_point start;
  data::DatasetWriter& writer;
  Quotas& quotas;
  CollectSummary& summary;

  /// Writes episodes [first, first + count) in plan order, each taken from `next`, until
  /// the quotas are full or `should_stop`; returns whether the run goes on after them.
  bool episodes(std::int64_t first, std::int64_t count,
                const std::function<std::vector<data::Sample>(std::int64_t)>& next) {
    for (std::int64_t k = first; k < first + count; ++k) {
      if (quotas.full()) return false;
      const Planned p = plan(config, setup, k);
      std::vector<data::Sample> samples = next(k);
      const Quotas::Decision d = quotas.decide(p, std::int64_t(samples.size()));
      if (d.take == 0) {
        if (options.should_stop && options.should_stop()) return false;
        continue;
      }
      for (const std::size_t i : spread(std::int64_t(samples.size()), d.take)) {
        samples[i].split = d.split;
        writer.append(samples[i]);
      }
      writer.end_episode();
      quotas.take(p, d);
      summary.pairs += d.take;
      ++summary.episodes;
      const double elapsed = seconds_since(start);
      if (options.on_progress) options.on_progress({summary.pairs, config.pairs, summary.episodes, elapsed});
      if (options.should_stop && options.should_stop()) return false;
    }
    return !quotas.full();
  }
};

/// Resume compares what the configurations mean, not their text: a comment or a
/// reformatted line must not block a resume, and a real change is named.
std::string same_provenance(const std::string& key, const std::string& stored, const std::string& given) {
  const bool yaml = key == "collect_config" || key == "sim_config" || key == "sensor_config" ||
                    key.rfind("scenario.", 0) == 0 || key.rfind("platform.", 0) == 0;
  if (yaml) {
    // the thread count changes nothing in the file
    const YamlDifference d = yaml_difference(
        stored, given, key == "collect_config" ? std::vector<std::string>{"threads"} : std::vector<std::string>{});
    if (!d.differs) return "";
    return "the partial file was made with " + key + " " + (d.key.empty() ? "" : d.key + " = ") + d.first +
           ", but the given configuration has " + d.second + "; delete the partial file to start over";
  }
  if (stored == given) return "";
  return "the partial file has " + key + " '" + stored + "' but this run has '" + given +
         "'; delete the partial file to start over";
}

}  // namespace

int worker_threads(const CollectConfig& c) {
  // more workers than cores only costs memory: the file is the same for any count
  return std::clamp(int(std::thread::hardware_concurrency()), 1, c.threads);
}

CollectSummary collect(const CollectConfig& c, const sim::ConfigPaths& paths, const std::string& out_path,
                       const CollectOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const dist::Communicator alone;
  const dist::Communicator& ranks = options.ranks != nullptr ? *options.ranks : alone;
  const Setup setup = load_setup(c, paths);
  Quotas quotas(c);
  CollectSummary summary;
  // only rank 0 touches the file; the others learn from it where the run goes on
  std::optional<data::DatasetWriter> writer;
  std::int64_t first = 0;
  if (ranks.is_root()) {
    const data::DatasetShape shape{setup.sensor.camera.height_px, setup.sensor.camera.width_px};
    writer = options.resume ? data::DatasetWriter::resume(out_path, shape, setup.attributes, same_provenance)
                            : data::DatasetWriter(out_path, shape, setup.attributes);
    if (options.resume) first = replay(c, setup, *writer, quotas, summary);
    summary.resumed_pairs = summary.pairs;
  }
  first = broadcast_value(ranks, first);
  {
    // each episode waiting for the writer holds its images (a few MB): bound how far ahead
    const int threads = worker_threads(c);
    const std::int64_t window = std::min(4 * std::int64_t(threads), std::int64_t(threads) + 8);
    const std::int64_t size = ranks.size();
    EpisodeQueue queue(first + ranks.rank(), size, window);
    const Workers workers(c, setup, queue, threads);
    summary.threads = threads;
    // Rounds: episode k is rank (k - first) % size's; in a round every rank hands rank 0
    // its next episode in one gather, rank 0 writes them in plan order and broadcasts
    // whether to go on. The workers keep `window` episodes ahead meanwhile, and rank 0
    // holds one episode per rank (a few MB each) at a time, far below MPI's 2 GiB a call.
    for (std::int64_t round = first;; round += size) {
      dist::ByteWriter mine;
      if (!ranks.is_root()) put_episode(mine, round + ranks.rank(), queue.take());
      const bool asked = ranks.any(!ranks.is_root() && options.should_stop && options.should_stop());
      const std::vector<dist::Bytes> blocks = ranks.gather(mine.take());
      bool go_on = false;
      if (ranks.is_root()) {
        std::vector<dist::ByteReader> theirs(blocks.begin(), blocks.end());
        const auto next = [&](std::int64_t k) {
          const std::int64_t from = (k - first) % size;
          return from == 0 ? queue.take() : get_episode(theirs[std::size_t(from)], k);
        };
        go_on = Writing{c, setup, options, start, *writer, quotas, summary}.episodes(round, size, next) && !asked;
      }
      if (!broadcast_value(ranks, go_on)) break;
    }
  }
  if (ranks.is_root()) {
    summary.complete = quotas.full();
    summary.train_pairs = quotas.train_done();
    summary.eval_pairs = quotas.eval_done();
    if (summary.complete) writer->finish();
  }
  // sent once the file is finished, so no rank ends before it is
  unpack_summary(ranks.broadcast(ranks.is_root() ? pack_summary(summary) : dist::Bytes{}), summary);
  summary.ranks = ranks.size();
  summary.seconds = seconds_since(start);
  return summary;
}

namespace {

CollectConfig collect_config_of(const ConfigNode& n, const std::string& text) {
  CollectConfig c;
  c.source = text;
  c.scenarios = n.references("scenarios");
  if (c.scenarios.empty()) n.fail("scenarios", "must list at least one scenario");
  c.sim_config = n.reference("sim_config", c.sim_config);
  c.sensor_config = n.reference("sensor_config", c.sensor_config);
  c.platform = n.reference("platform", c.platform);
  c.seed = std::uint64_t(n.integer("seed", 0, std::int64_t(1) << 62));
  c.pairs = n.integer("pairs", 1, 100000000);
  c.eval_pairs = n.integer("eval_pairs", 0, c.pairs - 1);
  c.eval_every_episodes = int(n.integer("eval_every_episodes", 2, 1000));
  c.record_every_steps = int(n.integer("record_every_steps", 1, 1000));
  c.pedestrian_perspectives = int(n.integer("pedestrian_perspectives", 0, 100));
  c.expert_noise_std = n.number("expert_noise_std", 0.0, 1.0, 0.0);
  c.threads = int(n.integer("threads", 1, 256));
  n.reject_unknown_keys();
  return c;
}

}  // namespace

CollectConfig load_collect_config(const std::string& path) {
  const ConfigNode n = ConfigNode::load_file(path);
  return collect_config_of(n, read_file(path));
}

CollectConfig parse_collect_config(const std::string& text, const std::string& origin) {
  return collect_config_of(ConfigNode::parse(text, origin), text);
}

}  // namespace socnav::collect
