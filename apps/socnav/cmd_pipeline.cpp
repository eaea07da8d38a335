// `socnav pipeline`: the paper in one command (collect, BC, GAIL, evaluate, report), each
// stage skipped when its output exists and was made from the same inputs; and
// `socnav report`, which rebuilds the run's page.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <utility>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "front_end.h"
#include "socnav/core/config.h"
#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/core/output.h"
#include "socnav/eval/report_page.h"
#include "socnav/learn/checkpoint.h"
#include "socnav/sim/config.h"

namespace socnav::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// configs/pipeline/*.yaml: which preset each stage uses.
struct PipelinePreset {
  std::string collect, bc;
  /// One GAIL stage per preset, each into a folder named after it.
  std::vector<std::string> gail;
  int seeds = 10;  ///< randomized evaluation episodes per scenario besides the test seeds
  std::vector<std::string> scenarios;
  /// Evaluated beside BC and GAIL.
  std::vector<std::string> baselines{"expert", "straight"};
  int threads = 2;
  std::string source;
};

PipelinePreset load_preset(const std::string& path) {
  check_input_file(path, "a pipeline preset");
  PipelinePreset p;
  p.source = read_file(path);
  const ConfigNode n = ConfigNode::parse(p.source, path);
  p.collect = n.text("collect");
  p.bc = n.text("bc");
  p.gail = n.one_or_more_texts("gail");
  const ConfigNode e = n.child("evaluate");
  p.seeds = int(e.integer("seeds", 0, 100000));
  p.scenarios = e.texts("scenarios");
  if (e.has("baselines")) p.baselines = e.texts("baselines");
  for (const std::string& b : p.baselines) {
    if (b != "expert" && b != "straight" && b != "untrained") {
      e.fail("baselines", "'" + b + "' is not one of expert, straight, untrained");
    }
  }
  p.threads = int(e.integer("threads", 1, 256, p.threads));
  e.reject_unknown_keys();
  n.reject_unknown_keys();
  return p;
}

/// FNV-1a over the parts, each prefixed by its length so that no two lists collide.
std::string fingerprint(const std::vector<std::string>& parts) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&](const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  };
  for (const std::string& part : parts) {
    const std::uint64_t n = part.size();
    mix(&n, sizeof n);
    mix(part.data(), part.size());
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

/// The worlds every stage simulates: every file of the scenario, sim, sensor and platform folders.
std::string world_text(const std::string& configs_dir) {
  std::string all;
  for (const char* folder : {"scenarios", "sim", "sensors", "platforms"}) {
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::path(configs_dir) / folder, ec)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) all += f.filename().string() + "\n" + read_file(f.string()) + "\n";
  }
  return all;
}

/// stages.json: per stage, the fingerprint of its inputs, whether it finished, its seconds
/// and its config text. Rewritten atomically at each stage's start and end, so a stage
/// killed mid-way is never recorded as done.
class StageLog {
 public:
  explicit StageLog(std::string path) : path_(std::move(path)) {
    if (!fs::exists(path_)) return;
    try {
      log_ = json::parse(read_file(path_));
    } catch (const json::exception&) {
      throw Error(path_ + ": not a readable pipeline log; remove it to rerun every stage");
    }
  }
  json& stage(const std::string& name) { return log_["stages"][name]; }
  void save() {
    log_["format"] = "socnav-pipeline";
    log_["version"] = 1;
    write_file_atomically(path_, log_.dump(1) + "\n");
  }
  const json& data() const { return log_; }
  json& root() { return log_; }
  /// The command that continues this run, for the message of a stop.
  std::string again;

 private:
  std::string path_;
  json log_ = json::object();
};

using Clock = std::chrono::steady_clock;

/// Runs a stage unless it already finished with the same fingerprint and its output is
/// there; a stage that started with the same fingerprint but did not finish is resumed
/// when `resume_from` (its checkpoint; empty: none) is there. Fingerprints cover the
/// inputs (configs, the world's files, upstream stages), not the software version, which
/// each stage records: a rebuilt socnav keeps finished stages. Returns what the stages
/// after it fingerprint: a token that changes whenever the stage runs again, so that a
/// rerun (say of a removed folder) reruns everything downstream.
std::string run_stage(StageLog& log, const std::string& name, const std::string& fp, const std::string& output,
                      const std::string& config_text, const std::string& resume_from,
                      const std::function<void(bool resume)>& body) {
  json& s = log.stage(name);
  if (!s.is_object()) s = json::object();
  const bool same = s.value("fingerprint", "") == fp;
  if (same && s.value("state", "") == "done" && fs::exists(output)) {
    spdlog::info("pipeline: {:<8} skipped: made from the same inputs ({})", name, output);
    s["ran"] = false;
    log.save();
    return s.value("made", fp);  // a log from before the tokens: the fingerprint stood for the output
  }
  const bool resume = same && s.value("state", "") == "started" && !resume_from.empty() && fs::exists(resume_from);
  const std::string why = resume ? "resuming where it was interrupted"
                          : !s.contains("fingerprint") ? "no earlier output"
                          : !same ? "its inputs changed"
                                  : "its output is missing";
  spdlog::info("pipeline: {:<8} runs: {}", name, why);
  s = {{"fingerprint", fp}, {"state", "started"}, {"config", config_text}, {"software", software_version()}};
  log.save();
  const auto t0 = Clock::now();
  try {
    body(resume);
  } catch (const Interrupted&) {
    // the stage's own advice (its --resume) is not the pipeline's
    throw Interrupted("pipeline: stopped in stage " + name + "; `" + log.again +
                      "` continues it from its last checkpoint and keeps the finished stages");
  }
  json& done = log.stage(name);
  done["state"] = "done";
  done["ran"] = true;
  done["seconds"] = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto made_ns = std::chrono::system_clock::now().time_since_epoch().count();
  done["made"] = fingerprint({fp, std::to_string(made_ns)});
  log.save();
  return done["made"].get<std::string>();
}

std::string seconds_text(double s) {
  return s < 120 ? fmt::format("{:.0f} s", s) : fmt::format("{:.0f} min {:02.0f} s", std::floor(s / 60), std::fmod(s, 60));
}

/// The GAIL stages a run's log names (a run from before there could be several has "gail").
std::vector<std::string> gail_stages(const json& log) {
  if (log.contains("gail_stages")) return log.at("gail_stages").get<std::vector<std::string>>();
  return {"gail"};
}

std::vector<std::string> stage_names(const json& log) {
  std::vector<std::string> names{"collect", "bc"};
  for (const std::string& g : gail_stages(log)) names.push_back(g);
  names.push_back("evaluate");
  return names;
}

/// The GAIL stages' names: their presets' file names, each once.
std::vector<std::string> gail_stage_names(const std::vector<std::string>& paths, const std::string& preset_path) {
  std::vector<std::string> names;
  for (const std::string& p : paths) {
    const std::string name = fs::path(p).stem().string();
    if (std::find(names.begin(), names.end(), name) != names.end() || name == "bc" || name == "eval") {
      throw Error(preset_path + ": gail: two stages would share the folder '" + name +
                  "': give GAIL presets distinct file names (not bc or eval)");
    }
    names.push_back(name);
  }
  return names;
}

}  // namespace

void build_report(const std::string& run_dir) {
  const std::string log_path = run_dir + "/stages.json";
  check_input_file(log_path, "the pipeline log of a run folder");
  const StageLog log(log_path);
  const json& stages = log.data().at("stages");
  eval::RunReport r;
  r.title = "socnav run " + fs::path(run_dir).filename().string();
  r.software_version = log.data().value("software", software_version());
  if (log.data().contains("preset")) r.facts.push_back({"preset", log.data().value("preset", "")});
  const std::vector<std::string> names = stage_names(log.data());
  double total = 0;
  for (const std::string& name : names) {
    if (!stages.contains(name)) continue;
    const json& s = stages.at(name);
    const double sec = s.value("seconds", 0.0);
    total += sec;
    r.facts.push_back({"stage " + name, s.value("state", "") == "done" ? seconds_text(sec) : "not finished"});
  }
  r.facts.push_back({"stages in all", seconds_text(total)});
  const std::string eval = run_dir + "/eval";
  if (fs::exists(eval + "/summary.json")) {
    const json per_scenario = json::parse(read_file(eval + "/summary.json")).value("platforms", json::object());
    std::vector<std::string> platforms;
    for (const auto& [scenario, names] : per_scenario.items()) {
      for (const std::string& p : names.get<std::vector<std::string>>()) {
        if (std::find(platforms.begin(), platforms.end(), p) == platforms.end()) platforms.push_back(p);
      }
    }
    if (!platforms.empty()) r.facts.push_back({"platform", fmt::format("{}", fmt::join(platforms, ", "))});
  }
  const std::vector<std::string> gails = gail_stages(log.data());
  for (const auto& [summary, where] : {std::pair{eval + "/summary.json", "On the test seeds, "},
                                       {eval + "/random/summary.json", "On the randomized seeds, "}}) {
    if (!fs::exists(summary)) continue;
    for (const std::string& sentence : eval::outcome_sentences(summary, gails, where)) r.outcome.push_back(sentence);
  }
  for (const std::string& g : gails) {
    const std::string best = run_dir + "/" + g + "/best.pt";
    if (fs::exists(best) && learn::read_checkpoint_meta(best).best_epoch == 0) {
      r.outcome.push_back(g + "'s best.pt is the BC start: no GAIL iteration beat it on its held-out seeds.");
    }
  }
  if (fs::exists(eval + "/summary.json")) r.evaluations.push_back({"Test seeds (10 per scenario)", eval + "/summary.json"});
  if (fs::exists(eval + "/random/summary.json")) {
    r.evaluations.push_back({"Randomized seeds", eval + "/random/summary.json"});
  }
  r.figures = {{"Behavior cloning losses (the paper's Fig. 6)",
                "mean +- one standard deviation over batches, per task and split", run_dir + "/bc/losses.png"}};
  for (const std::string& g : gails) {
    r.figures.push_back({"GAIL training curves: " + g,
                         "the critic (its Wasserstein estimate, what it tells apart and what it sees), sampled and "
                         "held-out episodes, the TRPO step",
                         run_dir + "/" + g + "/curves.png"});
  }
  const std::vector<eval::ReportFigure> evaluation_figures{
      {"Min-dist ratio over BC (the paper's Fig. 7)", "test seeds", eval + "/fig7_min_dist.png"},
      {"Travel-time ratio over BC (the paper's Fig. 7)", "test seeds", eval + "/fig7_travel_time.png"},
      {"Trajectories (the paper's Fig. 8)", "robot red, pedestrians blue, lines thickening with time",
       eval + "/fig8_trajectories.png"},
      {"Min-dist ratio over BC, randomized seeds", "", eval + "/random/fig7_min_dist.png"},
      {"Travel-time ratio over BC, randomized seeds", "", eval + "/random/fig7_travel_time.png"},
  };
  r.figures.insert(r.figures.end(), evaluation_figures.begin(), evaluation_figures.end());
  if (log.data().contains("preset_text")) r.texts.push_back({"pipeline preset", log.data().value("preset_text", "")});
  for (const std::string& name : names) {
    if (stages.contains(name)) r.texts.push_back({"stage " + name, stages.at(name).value("config", "")});
  }
  eval::write_report_page(run_dir + "/report.html", r);
}

void run_pipeline(const GlobalOptions& global, const std::string& preset_name, const std::string& out) {
  const auto start = Clock::now();
  const sim::ConfigPaths paths{global.configs_dir};
  const std::string preset_path = paths.resolve("pipeline", preset_name);
  const PipelinePreset p = load_preset(preset_path);
  const std::string collect_path = paths.resolve("collect", p.collect), bc_path = paths.resolve("train", p.bc);
  std::vector<std::string> gail_paths;
  for (const std::string& g : p.gail) gail_paths.push_back(paths.resolve("train", g));
  for (const auto& [what, path] : {std::pair{"collect", collect_path}, {"bc", bc_path}}) {
    check_input_file(path, std::string("the ") + what + " preset of " + preset_path);
  }
  for (const std::string& path : gail_paths) check_input_file(path, "a gail preset of " + preset_path);
  const std::vector<std::string> gail_names = gail_stage_names(gail_paths, preset_path);
  check_output_folder(out);
  fs::create_directories(out);
  StageLog log(out + "/stages.json");
  log.again = "socnav pipeline --preset " + preset_name + " --out " + out;
  const std::string version = software_version(), world = world_text(global.configs_dir);
  log.root()["preset"] = preset_name;
  log.root()["preset_text"] = p.source;
  log.root()["software"] = version;
  log.root()["gail_stages"] = gail_names;

  const std::string data = out + "/expert.h5";
  const std::string collect_text = read_file(collect_path);
  const std::string made_collect =
      run_stage(log, "collect", fingerprint({"collect", collect_text, world}), data, collect_text, data + ".partial",
                [&](bool resume) { collect_dataset(global, CollectRequest{collect_path, data, resume, !resume, 0}); });

  const std::string bc_text = read_file(bc_path);
  const std::string made_bc = run_stage(log, "bc", fingerprint({"bc", bc_text, made_collect}), out + "/bc/best.pt",
                                        bc_text, out + "/bc/last.pt", [&](bool resume) {
                                          train_behavior_cloning(TrainBcRequest{bc_path, data, out + "/bc", resume,
                                                                                !resume, std::nullopt});
                                        });

  std::vector<std::string> made_gail;
  for (std::size_t k = 0; k < gail_paths.size(); ++k) {
    const std::string gail_text = read_file(gail_paths[k]), dir = out + "/" + gail_names[k];
    made_gail.push_back(run_stage(
        log, gail_names[k], fingerprint({"gail", gail_text, world, made_collect, made_bc}), dir + "/best.pt",
        gail_text, dir + "/last.pt", [&](bool resume) {
          train_gail(global, TrainGailRequest{gail_paths[k], out + "/bc/best.pt", data, dir, resume, !resume,
                                              std::nullopt});
        }));
  }

  EvaluateRequest e;
  e.policies = {"bc=" + out + "/bc/best.pt"};
  for (const std::string& g : gail_names) e.policies.push_back(g + "=" + out + "/" + g + "/best.pt");
  e.policies.insert(e.policies.end(), p.baselines.begin(), p.baselines.end());
  e.scenarios = p.scenarios;
  e.out = out + "/eval";
  e.seeds = p.seeds;
  e.threads = p.threads;
  e.force = true;
  std::string scenarios_text;
  for (const std::string& s : p.scenarios) scenarios_text += s + " ";
  const std::string eval_text = fmt::format("policies: bc, {}, {}\nseeds: {}\nscenarios: [{}]\n",
                                            fmt::join(gail_names, ", "), fmt::join(p.baselines, ", "), p.seeds,
                                            scenarios_text);
  std::vector<std::string> eval_inputs{"evaluate", eval_text, world, made_bc};
  eval_inputs.insert(eval_inputs.end(), made_gail.begin(), made_gail.end());
  const std::string made_eval = run_stage(log, "evaluate", fingerprint(eval_inputs), e.out + "/summary.json",
                                          eval_text, "", [&](bool) { evaluate_policies(global, e); });

  std::vector<std::string> report_inputs{"report", made_collect, made_bc, made_eval, p.source};
  report_inputs.insert(report_inputs.end(), made_gail.begin(), made_gail.end());
  run_stage(log, "report", fingerprint(report_inputs), out + "/report.html", "", "", [&](bool) { build_report(out); });
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  spdlog::info("pipeline: done in {} -> {}/report.html", seconds_text(seconds), out);
}

void add_pipeline_command(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::string preset = "quick", out;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("pipeline", learning_command_description("pipeline"));
  cmd->add_option("--preset", o->preset, "quick, paper (configs/pipeline/) or a YAML file")->capture_default_str();
  cmd->add_option("--out", o->out, "run folder (stages whose output is there and up to date are skipped)")->required();
  cmd->callback([o, &global] { run_pipeline(global, o->preset, o->out); });

  auto dir = std::make_shared<std::string>();
  auto* report = app.add_subcommand("report", learning_command_description("report"));
  report->add_option("run_dir", *dir, "the run folder (with stages.json)")->required();
  report->callback([dir] {
    build_report(*dir);
    spdlog::info("report: {}/report.html", *dir);
  });
}

}  // namespace socnav::app
