// `socnav view` against a real evaluation: the frame it serves is the depth the rollout's
// policy saw, bit for bit; every route answers over loopback; bad requests get a 4xx and
// a message, never a crash; only loopback is bound unless told otherwise; an exported page
// holds every frame and needs no network; broken trajectory files are one-line errors.

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "error_of.h"
#include "socnav/core/io.h"
#include "socnav/eval/trajectory_io.h"
#include "socnav/rollout/engine.h"
#include "socnav/sensors/image_io.h"
#include "socnav/sim/config.h"
#include "socnav/view/server.h"
// last: it brings <resolv.h>, whose _res macro breaks Eigen's headers
#include <httplib.h>

namespace socnav::view {
namespace {

namespace fs = std::filesystem;
using socnav::testing::error_of;

const sim::ConfigPaths kPaths{SOCNAV_CONFIGS_DIR};

/// An evaluation of an untrained generator (it sees the depth), `straight` (it collides)
/// and the expert on passing and pillar_corridor (an obstacle): ten test seeds and two
/// randomized ones each.
class View : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = (fs::temp_directory_path() / ("socnav_view_" + std::to_string(getpid()))).string();
    fs::remove_all(dir_);
    const std::string command = std::string(SOCNAV_BINARY) +
                                " evaluate --policy untrained --policy straight --policy expert --scenario passing "
                                "--scenario pillar_corridor "
                                "--seeds 2 --threads 2 --out " +
                                dir_ + "/eval > " + dir_ + ".log 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << read_file(dir_ + ".log");
    run_ = new EvaluatedRun(dir_, SOCNAV_CONFIGS_DIR);
  }
  static void TearDownTestSuite() {
    delete run_;
    fs::remove_all(dir_);
    fs::remove(dir_ + ".log");
  }
  static std::string dir_;
  static EvaluatedRun* run_;
};

std::string View::dir_;
EvaluatedRun* View::run_ = nullptr;

/// The server on a free loopback port for the test's lifetime.
class RunningServer {
 public:
  explicit RunningServer(const EvaluatedRun& run, const std::string& host = "127.0.0.1") {
    thread_ = std::thread([&, host] {
      serve(
          run, {host, 0}, [&](int port) { port_ = port; }, [&] { return stop_.load(); });
    });
    while (port_ == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ~RunningServer() {
    stop_ = true;
    thread_.join();
  }
  int port() const { return port_; }
  httplib::Result get(const std::string& path) const {
    httplib::Client client("127.0.0.1", port_);
    return client.Get(path.c_str());
  }

 private:
  std::atomic<int> port_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST_F(View, ListsEveryEpisodeOfBothSeedSetsWithTheEvaluationsOutcomes) {
  // 3 policies x 2 scenarios x (10 test + 2 randomized seeds)
  EXPECT_EQ(run_->episodes().size(), 72u);
  const EpisodeEntry& collided = run_->find("straight/passing/1004");
  EXPECT_EQ(collided.id, "test/straight/passing/1004");
  EXPECT_EQ(collided.outcome, "collision_pedestrian");
  EXPECT_LT(collided.travel_time_s, 0);
  EXPECT_EQ(run_->find("expert/passing/1004").outcome, "reached_goal");
  std::size_t randomized = 0;
  for (const EpisodeEntry& e : run_->episodes()) randomized += e.set == "random";
  EXPECT_EQ(randomized, 12u);
  // driving straight at its goal, the robot runs into the pillar
  EXPECT_EQ(run_->find("straight/pillar_corridor/7001").outcome, "obstacle_collision");
  EXPECT_EQ(error_of([&] { run_->find("bc/passing/1004"); }),
            "no episode 'bc/passing/1004' (POLICY/SCENARIO/SEED) in " + dir_ + "/eval");
}

// `socnav view FILE.json`: a trajectory file alone is a run of one episode, with the same
// outcome and frames as in the evaluation that wrote it, and simulate's is the expert's.
TEST_F(View, OneTrajectoryFileAloneIsARunOfItsEpisode) {
  const std::string file = dir_ + "/eval/trajectories/straight/passing_1004.json";
  const EvaluatedRun alone(file, SOCNAV_CONFIGS_DIR);
  ASSERT_EQ(alone.episodes().size(), 1u);
  const EpisodeEntry& e = alone.find("straight/passing/1004");
  const EpisodeEntry& in_evaluation = run_->find("straight/passing/1004");
  EXPECT_EQ(e.outcome, in_evaluation.outcome);
  EXPECT_EQ(e.steps, in_evaluation.steps);
  EXPECT_EQ(e.collisions, in_evaluation.collisions);
  EXPECT_NEAR(e.min_dist_m, in_evaluation.min_dist_m, 1e-6);  // episodes.csv rounds
  for (const int step : {0, e.steps / 2, e.steps}) {
    EXPECT_EQ(alone.frame(e.id, step, FrameKind::Depth), run_->frame(in_evaluation.id, step, FrameKind::Depth));
  }

  const std::string simulated = dir_ + "/simulated.json";
  const std::string command = std::string(SOCNAV_BINARY) + " simulate --scenario passing --seed 1004 --out " +
                              simulated + " > " + dir_ + "_simulate.log 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_file(dir_ + "_simulate.log");
  const EvaluatedRun expert(simulated, SOCNAV_CONFIGS_DIR);
  ASSERT_EQ(expert.episodes().size(), 1u);
  EXPECT_EQ(expert.episodes().front().id, "test/expert/passing/1004");
  EXPECT_EQ(expert.episodes().front().outcome, "reached_goal");
  EXPECT_EQ(nlohmann::json::parse(expert.episodes_json())["episodes"].size(), 1u);
  EXPECT_EQ(expert.frame("test/expert/passing/1004", 0, FrameKind::Depth).size(),
            std::size_t(expert.width_px() * expert.height_px()) * sizeof(float));
  socnav::write_file_atomically(dir_ + "/not_a_trajectory.json", "{\"steps\": 3}");
  EXPECT_NE(error_of([&] { EvaluatedRun(dir_ + "/not_a_trajectory.json", SOCNAV_CONFIGS_DIR); })
                .find(dir_ + "/not_a_trajectory.json"),
            std::string::npos);
}

// The page colours depth frames with what the server sends: socnav render's colours
// (sensors::depth_colour), from 0 to far_m, and black for no return.
TEST_F(View, TheDepthColoursServedAreSocnavRendersFromNearToFar) {
  const nlohmann::json camera = nlohmann::json::parse(run_->episodes_json())["camera"];
  const double far_m = camera["far_m"].get<double>();
  ASSERT_EQ(camera["depth_colours"].size(), 256u);
  for (const int i : {1, 64, 128, 200, 255}) {
    const auto expected = sensors::depth_colour(float(far_m * i / 255.0), far_m);
    EXPECT_EQ(camera["depth_colours"][i], nlohmann::json({expected[0], expected[1], expected[2]})) << i;
  }
  // near is warm (red over blue), far cool
  EXPECT_GT(camera["depth_colours"][1][0].get<int>(), camera["depth_colours"][1][2].get<int>());
  EXPECT_GT(camera["depth_colours"][200][2].get<int>(), camera["depth_colours"][200][0].get<int>());
  EXPECT_EQ(camera["no_return_colour"], nlohmann::json({0, 0, 0}));
}

// the frame is rendered again from the recorded poses: it must be what the policy saw
TEST_F(View, TheServedFrameIsTheDepthTheRolloutSawBitForBit) {
  const sensors::SensorConfig sensors = sensors::load_sensor_config(kPaths.resolve("sensors", "paper"));
  const std::unique_ptr<rollout::Policy> policy = rollout::make_policy("untrained");
  rollout::RolloutOptions options;
  options.keep_steps = true;
  options.record_actions = true;
  const std::vector<sim::WorldSpec> worlds{sim::load_world_spec(kPaths, "passing"),
                                           sim::load_world_spec(kPaths, "pillar_corridor")};
  // the evaluation's own requests, in its order: a batched episode's decisions depend (by
  // rounding) on the episodes of its block, so the same list gives the same episodes
  std::vector<rollout::EpisodeRequest> requests;
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    for (const std::uint64_t seed : worlds[w].scenario.test_seeds) requests.push_back({w, seed});
  }
  std::vector<rollout::EpisodeResult> results;
  for (rollout::EpisodeResult& r : rollout::run_rollouts(worlds, sensors, *policy, requests, options)) {
    const std::uint64_t seed = r.request.seed;
    if (seed == 1003 || seed == 1007 || seed == 7001 || seed == 7004) results.push_back(std::move(r));
  }
  ASSERT_EQ(results.size(), 4u);
  for (const rollout::EpisodeResult& r : results) {
    const std::string id =
        "test/untrained/" + worlds[r.request.world].scenario.name + "/" + std::to_string(r.request.seed);
    ASSERT_EQ(run_->episode(id).steps, int(r.steps.size()));
    for (std::size_t k = 0; k < r.steps.size(); ++k) {
      const std::vector<float>& seen = r.steps[k].observation.depth;
      const std::string served = run_->frame(id, int(k), FrameKind::Depth);
      ASSERT_EQ(served.size(), seen.size() * sizeof(float));
      ASSERT_EQ(std::memcmp(served.data(), seen.data(), served.size()), 0) << id << " step " << k;
    }
    // the recorded actions are the policy's decisions
    const nlohmann::json episode = nlohmann::json::parse(run_->episode_json(id));
    for (std::size_t k = 0; k < r.steps.size(); ++k) {
      EXPECT_EQ(episode["steps"][k]["action"][0].get<double>(), double(r.steps[k].decision.action[0]));
      EXPECT_EQ(episode["steps"][k]["action"][1].get<double>(), double(r.steps[k].decision.action[1]));
    }
    EXPECT_TRUE(episode["steps"].back()["action"].is_null());
    // the map gets the obstacles as the seed placed them
    EXPECT_EQ(episode["obstacles"].size(), worlds[r.request.world].scenario.obstacles.size()) << id;
  }
}

// the expert's label beside the action: for the expert itself they are the same command
TEST_F(View, TheExpertsLabelIsWhatTheExpertDoesInTheSameState) {
  const nlohmann::json episode = nlohmann::json::parse(run_->episode_json("test/expert/passing/1002"));
  const nlohmann::json& steps = episode.at("steps");
  ASSERT_GT(steps.size(), 10u);
  for (std::size_t k = 0; k + 1 < steps.size(); ++k) {
    EXPECT_NEAR(steps[k]["action"][0].get<double>(), steps[k]["expert_action"][0].get<double>(), 1e-6) << k;
    EXPECT_NEAR(steps[k]["action"][1].get<double>(), steps[k]["expert_action"][1].get<double>(), 1e-6) << k;
  }
  // the nearest person and the speed from the recorded states
  const nlohmann::json& s = steps[5]["states"];
  const double dx = s[1]["x"].get<double>() - s[0]["x"].get<double>(),
               dy = s[1]["y"].get<double>() - s[0]["y"].get<double>();
  EXPECT_DOUBLE_EQ(steps[5]["nearest_m"].get<double>(), std::hypot(dx, dy));
  EXPECT_DOUBLE_EQ(steps[5]["speed_mps"].get<double>(), std::hypot(s[0]["vx"].get<double>(), s[0]["vy"].get<double>()));
}

TEST_F(View, EveryRouteAnswersOverLoopback) {
  const RunningServer server(*run_);
  for (const char* page : {"/", "/viewer.js", "/viewer.css"}) {
    const httplib::Result r = server.get(page);
    ASSERT_TRUE(r) << page;
    EXPECT_EQ(r->status, 200) << page;
    EXPECT_GT(r->body.size(), 500u) << page;
  }
  const httplib::Result list = server.get("/api/episodes");
  ASSERT_TRUE(list && list->status == 200);
  const nlohmann::json episodes = nlohmann::json::parse(list->body);
  EXPECT_EQ(episodes.at("episodes").size(), 72u);
  EXPECT_EQ(episodes.at("camera").at("width_px"), 80);
  // a randomized seed beyond 2^53 stays exact: it is text
  for (const nlohmann::json& e : episodes.at("episodes")) EXPECT_TRUE(e.at("seed").is_string());

  const std::string id = "test/straight/passing/1004";
  const httplib::Result episode = server.get("/api/episode?id=" + id);
  ASSERT_TRUE(episode && episode->status == 200);
  const nlohmann::json e = nlohmann::json::parse(episode->body);
  EXPECT_EQ(e.at("steps").size(), std::size_t(run_->episode(id).steps) + 1);
  EXPECT_EQ(e.at("outcome").at("result"), "collision_pedestrian");
  for (const auto& [kind, bytes, name] :
       {std::tuple{FrameKind::Depth, 4, "depth"}, std::tuple{FrameKind::Rgb, 3, "rgb"}}) {
    const httplib::Result frame = server.get("/api/frame?id=" + id + "&step=7&kind=" + name);
    ASSERT_TRUE(frame && frame->status == 200) << name;
    EXPECT_EQ(frame->body.size(), std::size_t(80 * 50 * bytes)) << name;
    EXPECT_EQ(frame->body, run_->frame(id, 7, kind)) << name;
  }
}

TEST_F(View, ARangeHeaderOfManyRangesIsRefusedNotMultiplied) {
  const RunningServer server(*run_);
  httplib::Client client("127.0.0.1", server.port());
  std::string ranges = "bytes=0-";
  for (int i = 0; i < 2600; ++i) ranges += ",0-";
  const httplib::Result many = client.Get("/api/episodes", {{"Range", ranges}});
  ASSERT_TRUE(many);
  EXPECT_EQ(many->status, 416);
  EXPECT_EQ(many->body, "one byte range at most, got 2601\n");
  const httplib::Result one = client.Get("/api/episodes", {{"Range", "bytes=0-9"}});
  ASSERT_TRUE(one);
  EXPECT_EQ(one->status, 206);
  EXPECT_EQ(one->body, server.get("/api/episodes")->body.substr(0, 10));
}

// Only files of the evaluation folder are read: a trajectory that is a symbolic link out
// of it is refused, so is one larger than an evaluation writes (16 MB; the largest of the
// paper preset's is 0.5 MB), before it is parsed.
TEST_F(View, ATrajectoryLinkedFromOutsideOrTooLargeIsNotRead) {
  const std::string copy = dir_ + "/linked";
  fs::copy(dir_ + "/eval", copy, fs::copy_options::recursive);
  const std::string episode = copy + "/trajectories/straight/passing_1004.json";
  const std::string outside = dir_ + "/outside.json";
  fs::rename(episode, outside);
  fs::create_symlink(outside, episode);
  const EvaluatedRun run(copy, SOCNAV_CONFIGS_DIR);
  EXPECT_EQ(error_of([&] { run.episode_json("test/straight/passing/1004"); }),
            episode + ": leads out of the evaluation folder (a symbolic link?): not served");
  fs::remove(episode);
  std::ofstream(episode) << std::string(17u << 20, ' ');
  EXPECT_EQ(error_of([&] { run.episode_json("test/straight/passing/1004"); }),
            episode + ": 17 MB, more than the viewer reads (16 MB)");
  EXPECT_NO_THROW(run.episode_json("test/expert/passing/1004"));
}

/// A loopback TCP connection to `port`, or -1.
int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(std::uint16_t(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd >= 0 && ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// Seconds a fresh client waits for /api/episodes (and that it got a 200).
double seconds_for_a_normal_request(const RunningServer& server) {
  const auto start = std::chrono::steady_clock::now();
  const httplib::Result r = server.get("/api/episodes");
  EXPECT_TRUE(r && r->status == 200);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The process's resident memory, MB.
double resident_mb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0.0;
}

// The campaign's attacks, short: 100 slowloris connections (a header byte each, now and
// then), 1,000 idle connections, a flood of header lines. Before, 8 slow connections held
// every worker (a probe waited 25 s), and one connection's 1.15 GB of headers were kept.
TEST_F(View, SlowIdleOrEndlessRequestHeadsNeitherBlockOtherClientsNorFillMemory) {
  const RunningServer server(*run_);
  std::vector<int> slow;
  for (int k = 0; k < 100; ++k) {
    slow.push_back(connect_to(server.port()));
    ASSERT_GE(slow.back(), 0);
    ASSERT_EQ(::send(slow.back(), "GET / HTTP/1.1\r\nX-a: ", 22, MSG_NOSIGNAL), 22);
  }
  for (int round = 0; round < 3; ++round) {
    for (const int fd : slow) (void)!::send(fd, "a", 1, MSG_NOSIGNAL);
    EXPECT_LT(seconds_for_a_normal_request(server), 1.0) << "round " << round;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  std::vector<int> idle;
  for (int k = 0; k < 1000; ++k) {
    idle.push_back(connect_to(server.port()));
    ASSERT_GE(idle.back(), 0) << "connection " << k;
  }
  EXPECT_LT(seconds_for_a_normal_request(server), 1.0);
  // a head that never ends: refused after 16 kB, and the memory stays
  const double before_mb = resident_mb();
  const int flood = connect_to(server.port());
  std::string lines = "GET / HTTP/1.1\r\n";
  while (lines.size() < (1u << 20)) lines += "X-Padding: " + std::string(8000, 'x') + "\r\n";
  (void)!::send(flood, lines.data(), lines.size(), MSG_NOSIGNAL);
  char answer[64] = {};
  EXPECT_GT(::recv(flood, answer, sizeof answer - 1, 0), 0);
  EXPECT_EQ(std::string(answer).substr(0, 12), "HTTP/1.1 431");
  EXPECT_LT(resident_mb() - before_mb, 50.0);
  // a slow head is dropped with a 408 once its 5 s are up
  std::this_thread::sleep_for(std::chrono::milliseconds(3000));
  char late[64] = {};
  EXPECT_GT(::recv(slow.front(), late, sizeof late - 1, 0), 0);
  EXPECT_EQ(std::string(late).substr(0, 12), "HTTP/1.1 408");
  for (const int fd : slow) ::close(fd);
  for (const int fd : idle) ::close(fd);
  ::close(flood);
  EXPECT_LT(seconds_for_a_normal_request(server), 1.0);
}

TEST_F(View, ASecondViewerOnABusyPortFailsWithInUse) {
  const RunningServer first(*run_);
  const std::string e = error_of([&] {
    serve(
        *run_, {"127.0.0.1", first.port()}, [](int) {}, [] { return true; });
  });
  EXPECT_NE(e.find("cannot listen on 127.0.0.1:" + std::to_string(first.port()) + " (in use"), std::string::npos) << e;
  const httplib::Result r = first.get("/api/episodes");
  EXPECT_TRUE(r && r->status == 200);
}

TEST_F(View, BadRequestsGetAFourHundredAndAMessageAndTheServerGoesOn) {
  const RunningServer server(*run_);
  const std::string frame = "/api/frame?id=test/straight/passing/1004";
  const std::vector<std::tuple<std::string, int, std::string>> cases{
      {"/api/episode?id=test/bc/passing/1004", 404, "no episode 'test/bc/passing/1004'"},
      {"/api/episode", 400, "missing parameter 'id'"},
      {frame + "&step=41&kind=depth", 404, "step 41 is outside episode 'test/straight/passing/1004' (steps 0 to 40)"},
      {frame + "&step=-1&kind=depth", 400, "step '-1' is not a whole number"},
      {frame + "&step=1e3&kind=depth", 400, "step '1e3' is not a whole number"},
      {frame + "&step=99999999999999999999&kind=depth", 400, "is not a whole number of at most 9 digits"},
      {frame + "&step=3&kind=ir", 400, "kind 'ir' is neither depth nor rgb"},
      {frame + "&kind=depth", 400, "missing parameter 'step'"},
      {"/api/frame?id=%ZZ%00&step=1&kind=depth", 404, "no episode"},
      {"/../../etc/passwd", 404, "no such page"},
      {"/api/../../../etc/passwd", 404, "no such page"},
      {"/api/episode?id=" + std::string(20000, 'a'), 414, "request refused (HTTP 414)"},
  };
  for (const auto& [path, status, message] : cases) {
    const httplib::Result r = server.get(path);
    ASSERT_TRUE(r) << path.substr(0, 80) << ": no answer";
    EXPECT_EQ(r->status, status) << path.substr(0, 80) << "\n" << r->body;
    EXPECT_NE(r->body.find(message), std::string::npos) << path.substr(0, 80) << "\n" << r->body;
    EXPECT_EQ(r->body.find("root:"), std::string::npos) << "a file outside the run was served";
  }
  const httplib::Result after = server.get("/api/episodes");
  ASSERT_TRUE(after);
  EXPECT_EQ(after->status, 200);
}

TEST_F(View, ABrokenEvaluationFolderIsOneLineNamingTheFileAndTheLine) {
  const std::string broken = dir_ + "/broken";
  fs::create_directories(broken);
  EXPECT_EQ(error_of([&] { EvaluatedRun(broken, SOCNAV_CONFIGS_DIR); }),
            broken + ": neither an evaluation folder (no summary.json) nor a run folder with eval/summary.json");
  fs::copy_file(dir_ + "/eval/summary.json", broken + "/summary.json");
  std::string table = read_file(dir_ + "/eval/episodes.csv");
  const std::size_t row = table.find('\n') + 1;
  // the second row's steps (its sixth field) made absurd
  std::size_t field = row;
  for (int i = 0; i < 5; ++i) field = table.find(',', field) + 1;
  table.replace(field, table.find(',', field) - field, "1e300");
  write_file_atomically(broken + "/episodes.csv", table);
  EXPECT_EQ(error_of([&] { EvaluatedRun(broken, SOCNAV_CONFIGS_DIR); }),
            broken + "/episodes.csv: line 2: steps '1e300' is not a count in [0, 1000000000]");
  write_file_atomically(broken + "/episodes.csv", "policy,scenario,seed\nbc,passing,1\n");
  EXPECT_EQ(error_of([&] { EvaluatedRun(broken, SOCNAV_CONFIGS_DIR); }),
            broken + "/episodes.csv: has no column 'outcome'");
  // a row's policy, scenario and seed name its trajectory file: none may lead out of the folder
  table = read_file(dir_ + "/eval/episodes.csv");
  table.replace(row, table.find(',', row) - row, "../../..");
  write_file_atomically(broken + "/episodes.csv", table);
  EXPECT_EQ(error_of([&] {
              EvaluatedRun(broken, SOCNAV_CONFIGS_DIR);
            }).rfind(broken + "/episodes.csv: line 2: policy '../../..' does not start with a letter or digit", 0),
            0u);
  write_file_atomically(broken + "/summary.json", "{\"results\": {}}");
  EXPECT_EQ(error_of([&] { EvaluatedRun(broken, SOCNAV_CONFIGS_DIR); }),
            broken + "/summary.json: not a socnav evaluation summary");
  write_file_atomically(broken + "/summary.json", "{\"format\": \"socnav-evaluation-summary\"}");
  const std::string message = error_of([&] { EvaluatedRun(broken, SOCNAV_CONFIGS_DIR); });
  EXPECT_EQ(message.rfind(broken + "/summary.json: ", 0), 0u) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

/// An IPv4 address of this machine other than loopback, or "" when it has none.
std::string non_loopback_address() {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return "";
  std::string found;
  for (ifaddrs* a = list; a && found.empty(); a = a->ifa_next) {
    if (!a->ifa_addr || a->ifa_addr->sa_family != AF_INET) continue;
    const auto* in = reinterpret_cast<const sockaddr_in*>(a->ifa_addr);
    if ((ntohl(in->sin_addr.s_addr) >> 24) == 127) continue;
    char text[INET_ADDRSTRLEN];
    inet_ntop(AF_INET, &in->sin_addr, text, sizeof text);
    found = text;
  }
  freeifaddrs(list);
  return found;
}

TEST_F(View, OnlyLoopbackIsBoundUnlessTheHostIsGiven) {
  EXPECT_EQ(ServeOptions{}.host, "127.0.0.1");
  const std::string other = non_loopback_address();
  if (other.empty()) GTEST_SKIP() << "this machine has no address but loopback to try";
  const RunningServer loopback(*run_);
  httplib::Client outside(other, loopback.port());
  outside.set_connection_timeout(2);
  EXPECT_FALSE(outside.Get("/api/episodes")) << "reachable on " << other;
  const RunningServer everywhere(*run_, "0.0.0.0");
  httplib::Client reached(other, everywhere.port());
  const httplib::Result r = reached.Get("/api/episodes");
  ASSERT_TRUE(r) << other;
  EXPECT_EQ(r->status, 200);
}

TEST_F(View, AnExportedPageHoldsEveryFrameOfItsEpisodesAndNeedsNoNetwork) {
  const std::string page = export_page(*run_, {"straight/passing/1004", "expert/passing/1004"});
  const std::string marker = "window.SOCNAV_DATA = ";
  const std::size_t at = page.find(marker);
  ASSERT_NE(at, std::string::npos);
  const std::size_t end = page.find(";</script>", at);
  const nlohmann::json data = nlohmann::json::parse(page.substr(at + marker.size(), end - at - marker.size()));
  EXPECT_EQ(data.at("episodes").at("episodes").size(), 2u);
  const nlohmann::json& frames = data.at("frames").at("test/straight/passing/1004");
  EXPECT_EQ(frames.at("depth").size(), 41u);
  EXPECT_EQ(frames.at("rgb").size(), 41u);
  // 80 x 50 float32 in base64
  EXPECT_EQ(frames.at("depth")[0].get<std::string>().size(), std::size_t((80 * 50 * 4 + 2) / 3 * 4));
  EXPECT_EQ(page.find("src=\"viewer.js\""), std::string::npos) << "the script is not inline";
  EXPECT_EQ(page.find("href=\"viewer.css\""), std::string::npos) << "the styles are not inline";
  for (const char* remote : {"http://", "https://", "//cdn"}) EXPECT_EQ(page.find(remote), std::string::npos) << remote;
  EXPECT_EQ(error_of([&] { export_page(*run_, {"straight/passing/9999"}); }),
            "no episode 'straight/passing/9999' (POLICY/SCENARIO/SEED) in " + dir_ + "/eval");
}

// The page embeds the evaluation folder's path: a name that opens an HTML comment and a
// script must not blank the page. No '<' is left in the data.
TEST_F(View, AnExportedPageKeepsItsDataWhateverTheFolderIsCalled) {
  const std::string odd = dir_ + "/odd <!--<script>";
  fs::copy(dir_ + "/eval", odd, fs::copy_options::recursive);
  const EvaluatedRun run(odd, SOCNAV_CONFIGS_DIR);
  const std::string page = export_page(run, {"straight/passing/1004"});
  const std::string marker = "window.SOCNAV_DATA = ";
  const std::size_t at = page.find(marker), end = page.find(";</script>", at);
  ASSERT_NE(at, std::string::npos);
  const std::string data = page.substr(at + marker.size(), end - at - marker.size());
  EXPECT_EQ(data.find('<'), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(data).at("episodes").at("run"), odd);
}

/// `command`'s output and exit code.
std::pair<std::string, int> output_of(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  return {out, WEXITSTATUS(pclose(pipe))};
}

/// The "pixels sha256 ..." the browser test prints for the depth canvas at step 0.
std::string depth_hash(const std::string& output) {
  const std::size_t at = output.find("pixels sha256 ");
  return at == std::string::npos ? "" : output.substr(at + 14, 64);
}

// the page as a person uses it, in headless Chromium: tests/browser/view_test.mjs picks a
// collision from the table, plays it, seeks, compares, and fails on any console error;
// then the exported page of that episode, from file:// with no server, shows the same
// first depth frame
// The address it prints is one a browser opens: an IPv6 host stands in brackets.
TEST_F(View, AnIpv6HostIsPrintedInBrackets) {
  const auto [out, code] =
      output_of("timeout -s INT 3 " + std::string(SOCNAV_BINARY) + " view " + dir_ + " --host ::1 --port 0");
  if (out.find("cannot") != std::string::npos) GTEST_SKIP() << "no IPv6 loopback here: " << out;
  EXPECT_NE(out.find(" at http://[::1]:"), std::string::npos) << out;
}

TEST_F(View, InHeadlessChromiumACollisionPlaysSeeksAndItsExportShowsTheSameFirstFrame) {
  if (std::system("command -v chromium > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "chromium is not installed (scripts/bootstrap installs it)";
  }
  const std::string script = std::string(SOCNAV_BROWSER_TEST_DIR) + "/view_test.mjs";
  ASSERT_TRUE(fs::exists(std::string(SOCNAV_BROWSER_TEST_DIR) + "/node_modules/playwright-core"))
      << "playwright-core is not installed in tests/browser: scripts/bootstrap installs it (npm ci)";
  const std::string shots = SOCNAV_SCREENSHOT_DIR;
  fs::create_directories(shots);
  const std::string log = dir_ + "/view.log";
  const pid_t pid = fork();
  if (pid == 0) {
    const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, STDOUT_FILENO);
    dup2(out, STDERR_FILENO);
    execl(SOCNAV_BINARY, SOCNAV_BINARY, "view", (dir_ + "/eval").c_str(), "--port", "0", nullptr);
    _exit(127);
  }
  std::string address;
  for (int i = 0; i < 300 && address.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::string printed = fs::exists(log) ? read_file(log) : "";
    const std::size_t at = printed.find("http://127.0.0.1:");
    if (at != std::string::npos && printed.find(' ', at) != std::string::npos) {
      address = printed.substr(at, printed.find(' ', at) - at);
    }
  }
  ASSERT_FALSE(address.empty()) << read_file(log);
  const auto [served, served_code] = output_of("node " + script + " " + address + " " + shots);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_EQ(served_code, 0) << served;
  // the episode the test played, as the page's table named it
  const std::size_t first = served.find("(first: ");
  ASSERT_NE(first, std::string::npos) << served;
  const std::string played = served.substr(first + 8, served.find(',', first) - first - 8);
  EXPECT_EQ(run_->episode(played).outcome.rfind("collision", 0), 0u) << played;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "socnav view after Ctrl-C:\n" << read_file(log);
  for (const char* shot : {"view_table.png", "view_player.png"}) EXPECT_TRUE(fs::exists(shots + "/" + shot)) << shot;

  const std::string page = dir_ + "/collision.html";  // SET/POLICY/SCENARIO/SEED names it too
  const auto [exported, export_code] =
      output_of(std::string(SOCNAV_BINARY) + " view " + dir_ + " --export " + page + " --episode " + played);
  ASSERT_EQ(export_code, 0) << exported;
  const auto [offline, offline_code] = output_of("node " + script + " --file " + page + " " + shots);
  EXPECT_EQ(offline_code, 0) << offline;
  EXPECT_EQ(depth_hash(offline), depth_hash(served)) << served << "\n" << offline;
  EXPECT_EQ(depth_hash(served).size(), 64u) << served;
}

TEST(TrajectoryFile, WhatIsWrittenReadsBackExactly) {
  sim::Trajectory t;
  t.scenario = "passing";
  t.seed = 18446744073709551615ull;
  t.dt_s = 0.1;
  t.platform = "sim_agent";
  t.walls = {{{-1.0, 2.0}, {3.0, 2.0}}};
  sim::AgentState robot, walker;
  robot.kind = sim::AgentKind::Robot;
  walker.id = 1;
  walker.group = 0;
  walker.position = {0.1 + 0.2, 1.0 / 3.0};
  t.frames = {{robot, walker}, {robot, walker}};
  t.t_s = {0.0, 0.1};
  t.actions = {{0.5, -1.0 / 7.0}};
  t.expert_actions = {{0.25, 0.125}};
  t.summary.outcome = sim::EpisodeOutcome::ObstacleCollision;
  sim::Obstacle pillar, crate;
  pillar.centre = {1.0 / 3.0, 2.0};
  pillar.radius_m = 0.35;
  crate.shape = sim::ObstacleShape::Box;
  crate.centre = {-1.5, 0.1};
  crate.half_size_m = {0.6, 0.25};
  crate.yaw_rad = 1.0 / 7.0;
  crate.height_m = 0.8;
  t.obstacles = {pillar, crate};
  const sim::Trajectory back = eval::trajectory_from_json(eval::trajectory_to_json(t), "t.json");
  ASSERT_EQ(back.obstacles.size(), 2u);
  EXPECT_EQ(back.obstacles[0].shape, sim::ObstacleShape::Cylinder);
  EXPECT_EQ(back.obstacles[0].centre, pillar.centre);
  EXPECT_EQ(back.obstacles[0].radius_m, pillar.radius_m);
  EXPECT_EQ(back.obstacles[1].shape, sim::ObstacleShape::Box);
  EXPECT_EQ(back.obstacles[1].half_size_m, crate.half_size_m);
  EXPECT_EQ(back.obstacles[1].yaw_rad, crate.yaw_rad);
  EXPECT_EQ(back.obstacles[1].height_m, 0.8);
  EXPECT_EQ(back.seed, t.seed);
  EXPECT_EQ(back.frames[1][1].position, walker.position);
  EXPECT_EQ(back.frames[1][1].group, 0);
  EXPECT_EQ(back.actions, t.actions);
  EXPECT_EQ(back.expert_actions, t.expert_actions);
  EXPECT_EQ(back.summary.outcome, sim::EpisodeOutcome::ObstacleCollision);
  EXPECT_EQ(eval::trajectory_to_json(back), eval::trajectory_to_json(t));
}

TEST(TrajectoryFile, BrokenFilesAreOneLineErrorsNamingTheFileAndThePlace) {
  const std::string good =
      R"({"format":"socnav-trajectory","version":2,"scenario":"s","seed":1,"dt_s":0.1,"platform":"p",)"
      R"("agents":[{"id":0,"kind":"robot","radius_m":0.25,"preferred_speed_mps":1.2,"group":null}],"walls":[],)"
      R"("steps":[{"t_s":0,"states":[{"id":0,"x":0,"y":0,"vx":0,"vy":0,"heading":0,"goal_x":1,"goal_y":0}]}],)"
      R"("outcome":{"result":"timeout","reached_goal":false,"collisions":0,"travel_time_s":0,"min_dist_m":1}})";
  EXPECT_NO_THROW(eval::trajectory_from_json(good, "f.json"));
  const auto broken = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    return error_of([&] { eval::trajectory_from_json(text, "f.json"); });
  };
  EXPECT_EQ(broken("\"version\":2", "\"version\":3"), "f.json: version: is 3; this socnav reads 1 and 2");
  EXPECT_EQ(broken("socnav-trajectory", "socnav-evaluation-summary"),
            "f.json: is not a trajectory file (format socnav-trajectory)");
  EXPECT_EQ(broken("\"x\":0", "\"x\":\"0\""), "f.json: steps[0].states[0].x: is not a finite number");
  EXPECT_EQ(broken("\"x\":0", "\"x\":1e400"),
            "f.json: not a readable trajectory file ([json.exception.out_of_range.406] number overflow parsing "
            "'1e400')");
  EXPECT_EQ(broken("\"states\":[{", "\"states\":[{\"id\":0},{"), "f.json: steps[0].states: has 2 agents, the file 1");
  EXPECT_EQ(broken("\"kind\":\"robot\"", "\"kind\":\"pedestrian\""), "f.json: agents: does not start with the robot");
  EXPECT_EQ(broken("\"seed\":1", "\"seed\":-1"), "f.json: seed: is not a whole number >= 0");
  EXPECT_EQ(broken("\"walls\":[]", "\"walls\":{}"), "f.json: walls: is not a list");
  EXPECT_EQ(broken("\"collisions\":0", "\"collisions\":1e300"),
            "f.json: outcome.collisions: is not a whole number in [0, 36000]");
  EXPECT_EQ(broken("\"timeout\"", "\"lost\""), "f.json: outcome.result: 'lost' is not an outcome");
  EXPECT_EQ(broken("\"t_s\":0,", "\"t_s\":0,\"action\":[1],"), "f.json: steps[0].action: is not two finite numbers");
  const std::string pillar =
      R"("walls":[],"obstacles":[{"shape":"cylinder","x":1,"y":0,"radius_m":0.3,"height_m":2}],)";
  EXPECT_EQ(broken("\"walls\":[],", pillar), "");
  std::string cone = pillar;
  cone.replace(cone.find("cylinder"), 8, "cone");
  EXPECT_EQ(broken("\"walls\":[],", cone), "f.json: obstacles[0].shape: 'cone' is neither box nor cylinder");
  std::string flat = pillar;
  flat.replace(flat.find("\"radius_m\":0.3"), 14, "\"radius_m\":-1");
  EXPECT_EQ(broken("\"walls\":[],", flat), "f.json: obstacles[0].radius_m: is -1, outside [0, 1000]");
  // sizes and places a world can have, not merely finite numbers
  EXPECT_EQ(broken("\"radius_m\":0.25", "\"radius_m\":-5"), "f.json: agents[0].radius_m: is -5, outside [0.01, 10]");
  EXPECT_EQ(broken("\"radius_m\":0.25", "\"radius_m\":1e9"),
            "f.json: agents[0].radius_m: is 1e+09, outside [0.01, 10]");
  EXPECT_EQ(broken("\"x\":0", "\"x\":1e308"), "f.json: steps[0].states[0].x: is 1e+308, outside [-1e+06, 1e+06]");
  EXPECT_EQ(broken("\"walls\":[]", "\"walls\":[[0,0,1,0],[2,2,2,2]]"), "f.json: walls[1]: has zero length");
  std::string many = "\"walls\":[";
  for (int i = 0; i < 10001; ++i) many += std::string(i ? "," : "") + "[0,0,1," + std::to_string(i) + "]";
  EXPECT_EQ(broken("\"walls\":[]", many + "]"), "f.json: walls: has 10001 items, more than 10000");
  EXPECT_EQ(broken("\"walls\":[],", R"("walls":[],"obstacles":[{"shape":"box","x":1,"y":0}],)"),
            "f.json: obstacles[0]: has no 'half_x_m'");
  const std::string message = error_of([&] { eval::trajectory_from_json(good.substr(0, 100), "f.json"); });
  EXPECT_EQ(message.rfind("f.json: ", 0), 0u) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

}  // namespace
}  // namespace socnav::view
