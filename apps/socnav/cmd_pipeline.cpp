// `socnav pipeline`: the paper in one command (collect, BC, GAIL, evaluate, report), each
// stage skipped when its output exists and was made from the same inputs; and
// `socnav report`, which rebuilds the run's page.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <utility>

#include "commands.h"
#include "front_end.h"
#include "interrupt.h"
#include "socnav/core/clock.h"
#include "socnav/core/config.h"
#include "socnav/core/csv.h"
#include "socnav/core/error.h"
#include "socnav/rollout/policy.h"
#include "socnav/core/io.h"
#include "socnav/core/json.h"
#include "socnav/core/output.h"
#include "socnav/data/dataset.h"
#include "socnav/eval/line_plot.h"
#include "socnav/eval/report_page.h"
#include "socnav/learn/checkpoint_meta.h"
#include "socnav/sim/config.h"

namespace socnav::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// configs/pipeline/*.yaml: which preset each stage uses.
struct PipelinePreset {
  std::string collect, bc;
  /// The collection of GAIL's expert demonstrations, the critic's (empty: BC's data set).
  std::string gail_collect;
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
  p.collect = n.reference("collect");
  p.bc = n.reference("bc");
  p.gail = n.one_or_more_references("gail");
  p.gail_collect = n.reference("gail_collect", "");
  const ConfigNode e = n.child("evaluate");
  p.seeds = int(e.integer("seeds", 0, 100000));
  p.scenarios = e.references("scenarios");
  if (e.has("baselines")) p.baselines = e.texts("baselines");
  const std::vector<std::string>& known = rollout::builtin_policy_names();
  for (const std::string& b : p.baselines) {
    if (std::find(known.begin(), known.end(), b) == known.end()) {
      e.fail("baselines", "'" + b + "' is not one of " + fmt::format("{}", fmt::join(known, ", ")));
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

/// The text of every file a config names by path (a scenario of your own, the platform
/// file that scenario names): an edit to any of them reruns the stage.
std::string referenced_text(const std::string& config_path) {
  std::string all;
  for (const std::string& f : referenced_files(config_path)) all += "\n" + f + "\n" + read_file(f);
  return all;
}

/// A stage config's own top-level `seed:` (its base's, for a variant), which a chain seed moves.
std::uint64_t config_seed(const std::string& path) {
  const ConfigNode n = ConfigNode::parse(resolve_base(read_file(path), path), path);
  return std::uint64_t(n.integer("seed", 0, std::int64_t(1) << 62));
}

/// stages.json: per stage, the fingerprint of its inputs, whether it finished, its seconds
/// and its config text. Rewritten atomically at each stage's start and end, so a stage
/// killed mid-way is never recorded as done.
class StageLog {
 public:
  /// A run continues past an unreadable log (`start_afresh`); a report refuses it.
  StageLog(std::string path, bool start_afresh) : path_(std::move(path)) {
    if (!fs::exists(path_)) return;
    try {
      log_ = read_json_file(path_, "pipeline log");
      check_shape(log_);
    } catch (const Error& e) {
      if (!start_afresh) throw;
      // what it says cannot be trusted, so every stage counts as not done; the file stays
      const std::string kept = path_ + ".unreadable";
      fs::rename(path_, kept);
      spdlog::warn("{}; kept as {}, and every stage runs again", e.what(), kept);
      log_ = json::object();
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
  /// What run_stage and the report read, of the types they read it as.
  void check_shape(const json& log) const {
    const auto fail = [&](const std::string& key, const std::string& want) {
      throw Error(path_ + ": not a readable pipeline log (" + key + " is not " + want + ")");
    };
    if (!log.is_object()) fail("the top level", "an object");
    if (log.contains("gail_stages")) {
      if (!log["gail_stages"].is_array()) fail("gail_stages", "a list of names");
      for (const json& g : log["gail_stages"])
        if (!g.is_string()) fail("gail_stages", "a list of names");
    }
    if (!log.contains("stages")) return;
    if (!log["stages"].is_object()) fail("stages", "an object");
    for (const auto& [name, stage] : log["stages"].items()) {
      if (!stage.is_object()) fail("stages." + name, "an object");
      for (const char* key : {"fingerprint", "state", "config", "software", "made", "output"}) {
        if (stage.contains(key) && !stage[key].is_string()) fail("stages." + name + "." + key, "a string");
      }
      if (stage.contains("seconds") && !stage["seconds"].is_number()) fail("stages." + name + ".seconds", "a number");
      if (stage.contains("ran") && !stage["ran"].is_boolean()) fail("stages." + name + ".ran", "true or false");
    }
  }

  std::string path_;
  json log_ = json::object();
};

using Clock = SteadyClock;

/// Why a stage's output (or its checkpoint to resume from) cannot be used, as its own
/// loader says (a checkpoint of an earlier socnav, a damaged file), or "" when it can.
std::string unusable(const std::string& path) {
  try {
    const std::string ext = fs::path(path).extension().string();
    if (ext == ".pt") learn::read_checkpoint_meta(path);
    if (ext == ".h5") (void)data::DatasetReader(path).size();
    if (ext == ".csv") check_csv_table(path);
    if (ext == ".png" && read_file(path).rfind("\x89PNG\r\n\x1a\n", 0) != 0) throw Error(path + ": not a PNG image");
    if (fs::path(path).filename() == "summary.json") eval::read_evaluation_summary(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// What a finished stage's output held when the stage made it (its size and a hash of its
/// bytes), so that a file replaced since (another data set, an edited summary) is not taken
/// for the stage's own, while a run copied, rsynced or restored elsewhere still is.
std::string output_stamp(const std::string& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  return ec ? "" : std::to_string(size) + " bytes, content " + fingerprint({read_file(path)});
}

/// Whether `path` is the file `stamp` describes; a stamp of an earlier socnav holds the
/// file's time of change instead of its content, and is compared so.
bool stamp_matches(const std::string& stamp, const std::string& path) {
  if (stamp.find(", changed ") == std::string::npos) return stamp == output_stamp(path);
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  const auto changed = fs::last_write_time(path, ec).time_since_epoch().count();
  return !ec && stamp == std::to_string(size) + " bytes, changed " + std::to_string(changed);
}

/// The stamps of a stage's outputs, in order, as stages.json keeps them.
std::string outputs_stamp(const std::vector<std::string>& outputs) {
  std::string stamps;
  for (const std::string& o : outputs) stamps += (stamps.empty() ? "" : "; ") + output_stamp(o);
  return stamps;
}

/// What is wrong with a finished stage's outputs: the first one missing, the first that
/// does not load (its loader's words), or the first replaced since the stage made it.
struct OutputCheck {
  std::string missing, broken, replaced;
  bool usable() const { return missing.empty() && broken.empty() && replaced.empty(); }
};

OutputCheck check_outputs(const json& stage, const std::vector<std::string>& outputs) {
  OutputCheck c;
  for (const std::string& o : outputs) {
    if (!fs::exists(o)) {
      c.missing = o;
      return c;
    }
  }
  for (const std::string& o : outputs) {
    c.broken = unusable(o);
    if (!c.broken.empty()) return c;
  }
  // a log from before the stamps has none, and one from before a stage had several stamped
  // only its first: the outputs it did not stamp are taken as they are
  if (!stage.contains("output")) return c;
  std::stringstream stored(stage["output"].get<std::string>());
  std::string stamp;
  for (std::size_t i = 0; i < outputs.size() && std::getline(stored, stamp, ';'); ++i) {
    if (i > 0 && !stamp.empty() && stamp.front() == ' ') stamp.erase(0, 1);
    if (!stamp_matches(stamp, outputs[i])) {
      c.replaced = outputs[i];
      return c;
    }
  }
  return c;
}

/// A training stage's outputs: the best checkpoint first (what later stages read), the last
/// one (to train on from), the metrics and their figure.
std::vector<std::string> run_outputs(const std::string& dir, const std::string& figure) {
  return {dir + "/best.pt", dir + "/last.pt", dir + "/metrics.csv", dir + "/" + figure};
}

/// Runs a stage unless it already finished with the same fingerprint and its outputs are
/// there, load, and are the files it made; a stage that started with the same fingerprint
/// but did not finish is resumed when `resume_from` (its checkpoint; empty: none) is there.
/// Fingerprints cover the inputs (configs, the world's files, upstream stages), not the
/// software version, which each stage records: a rebuilt socnav keeps finished stages.
/// Returns what the stages after it fingerprint: a token that changes whenever the stage
/// runs again, so that a rerun (say of a removed folder) reruns everything downstream.
std::string run_stage(StageLog& log, const std::string& name, const std::string& fp,
                      const std::vector<std::string>& outputs, const std::string& config_text,
                      const std::string& resume_from, const std::function<void(bool resume)>& body) {
  json& s = log.stage(name);
  if (!s.is_object()) s = json::object();
  const bool same = s.value("fingerprint", "") == fp;
  const bool finished = same && s.value("state", "") == "done";
  const OutputCheck found = finished ? check_outputs(s, outputs) : OutputCheck{};
  if (finished && found.usable()) {
    spdlog::info("pipeline: {:<8} skipped: made from the same inputs ({})", name, outputs.front());
    s["ran"] = false;
    log.save();
    return s.value("made", fp);  // a log from before the tokens: the fingerprint stood for the output
  }
  const bool resume = same && s.value("state", "") == "started" && !resume_from.empty() && fs::exists(resume_from) &&
                      unusable(resume_from).empty();
  const std::string why = resume                       ? "resuming where it was interrupted"
                          : !s.contains("fingerprint") ? "no earlier output"
                          : !same                      ? "its inputs changed"
                          : !finished                  ? "it did not finish"
                          : !found.missing.empty()     ? "its output " + found.missing + " is missing"
                          : !found.broken.empty()      ? "its output does not load (" + found.broken + ")"
                                                  : "its output changed since it was made (" + found.replaced + ")";
  spdlog::info("pipeline: {:<8} runs: {}", name, why);
  // a resumed stage's time includes the runs before its interruptions (a killed run's is lost)
  const double earlier_s = resume ? s.value("seconds", 0.0) : 0.0;
  s = {{"fingerprint", fp},
       {"state", "started"},
       {"config", config_text},
       {"software", software_version()},
       {"seconds", earlier_s}};
  log.save();
  const auto t0 = Clock::now();
  try {
    body(resume);
  } catch (const Interrupted&) {
    log.stage(name)["seconds"] = earlier_s + seconds_since(t0);
    log.save();
    // the stage's own advice (its --resume) is not the pipeline's
    throw Interrupted("pipeline: stopped in stage " + name + "; `" + log.again +
                      "` continues it from its last checkpoint and keeps the finished stages");
  }
  json& done = log.stage(name);
  done["state"] = "done";
  done["ran"] = true;
  done["seconds"] = earlier_s + seconds_since(t0);
  const auto made_ns = std::chrono::system_clock::now().time_since_epoch().count();
  done["made"] = fingerprint({fp, std::to_string(made_ns)});
  done["output"] = outputs_stamp(outputs);
  log.save();
  // a signal in the stage's last step: the stage finished, the pipeline still stops
  if (InterruptGuard::stop_requested()) {
    throw Interrupted("pipeline: stopped after stage " + name + "; `" + log.again +
                      "` continues with the next stage and keeps the finished ones");
  }
  return done["made"].get<std::string>();
}

std::string seconds_text(double s) {
  return s < 120 ? fmt::format("{:.0f} s", s)
                 : fmt::format("{:.0f} min {:02.0f} s", std::floor(s / 60), std::fmod(s, 60));
}

/// The GAIL stages a run's log names (a run from before there could be several has "gail").
std::vector<std::string> gail_stages(const json& log) {
  if (log.contains("gail_stages")) return log.at("gail_stages").get<std::vector<std::string>>();
  return {"gail"};
}

std::vector<std::string> stage_names(const json& log) {
  std::vector<std::string> names{"collect"};
  if (log.contains("stages") && log["stages"].contains("collect_gail")) names.push_back("collect_gail");
  names.push_back("bc");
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

namespace {

/// The robots an evaluation drove, from its summary.json's `platforms`.
std::vector<std::string> evaluated_platforms(const json& summary) {
  std::vector<std::string> platforms;
  if (!summary.contains("platforms") || !summary["platforms"].is_object()) return platforms;
  for (const auto& [scenario, names] : summary["platforms"].items()) {
    if (!names.is_array()) continue;
    for (const json& p : names) {
      if (p.is_string() && std::find(platforms.begin(), platforms.end(), p) == platforms.end()) platforms.push_back(p);
    }
  }
  return platforms;
}

/// Fig. 8's panels into the viewer: a row per policy, a column per scenario, in the
/// summary's orders (as `eval::write_policy_trajectories` lays them out), the test seeds.
std::vector<std::vector<std::string>> trajectory_panel_links(const json& summary) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& policy : summary.at("policies")) {
    rows.emplace_back();
    for (const auto& scenario : summary.at("scenarios")) {
      rows.back().push_back(eval::viewer_fragment(scenario.get<std::string>(), policy.get<std::string>(), "test"));
    }
  }
  return rows;
}

/// What an evaluation folder adds to a page: the platform, the outcome of `stated`
/// policies in words, the tables and the figures of the test and the randomized seeds.
void add_evaluation(eval::RunReport& r, const std::string& eval, const std::vector<std::string>& stated) {
  if (!fs::exists(eval + "/summary.json")) return;
  const json summary = eval::read_evaluation_summary(eval + "/summary.json");
  const std::vector<std::string> platforms = evaluated_platforms(summary);
  const std::string reference = summary.contains("reference_policy") && summary["reference_policy"].is_string()
                                    ? summary["reference_policy"]
                                    : "";
  if (!platforms.empty()) r.facts.push_back({"platform", fmt::format("{}", fmt::join(platforms, ", "))});
  for (const auto& [summary, where] : {std::pair{eval + "/summary.json", "On the test seeds, "},
                                       {eval + "/random/summary.json", "On the randomized seeds, "}}) {
    if (!fs::exists(summary)) continue;
    for (const std::string& sentence : eval::outcome_sentences(summary, stated, where)) r.outcome.push_back(sentence);
  }
  r.evaluations.push_back({"Test seeds", eval + "/summary.json", "test"});
  if (fs::exists(eval + "/random/summary.json")) {
    r.evaluations.push_back({"Randomized seeds", eval + "/random/summary.json", "random"});
  }
  r.viewer_url = "http://127.0.0.1:8470/";
  r.viewer_command = "socnav view " + eval;
  const std::vector<eval::ReportFigure> figures{
      {"Min-dist ratio over " + reference + " (the paper's Fig. 7)", "test seeds", eval + "/fig7_min_dist.png", {}},
      {"Travel-time ratio over " + reference + " (the paper's Fig. 7)", "test seeds", eval + "/fig7_travel_time.png",
       {}},
      {"Trajectories (the paper's Fig. 8)",
       "robot red, pedestrians blue, lines thickening with time; a panel opens its episodes in the viewer",
       eval + "/fig8_trajectories.png", trajectory_panel_links(summary)},
      {"Min-dist ratio over " + reference + ", randomized seeds", "", eval + "/random/fig7_min_dist.png", {}},
      {"Travel-time ratio over " + reference + ", randomized seeds", "", eval + "/random/fig7_travel_time.png", {}},
  };
  for (const eval::ReportFigure& f : figures) {
    if (fs::exists(f.png_path) || f.png_path.find("/random/") == std::string::npos) r.figures.push_back(f);
  }
}

/// The stage times of one run's log, into `r`'s facts (each fact's name led by `prefix`);
/// returns their sum.
double add_stage_times(eval::RunReport& r, const StageLog& log, const std::string& prefix) {
  const json& stages = log.data().at("stages");
  double total = 0;
  for (const std::string& name : stage_names(log.data())) {
    if (!stages.contains(name)) continue;
    const json& s = stages.at(name);
    const double sec = s.value("seconds", 0.0);
    total += sec;
    r.facts.push_back({prefix + "stage " + name, s.value("state", "") == "done" ? seconds_text(sec) : "not finished"});
  }
  return total;
}

/// One chain's training figures: BC's losses and each GAIL stage's curves.
void add_training_figures(eval::RunReport& r, const std::string& dir, const std::vector<std::string>& gails,
                          const std::string& which) {
  r.figures.push_back({"Behavior cloning losses (the paper's Fig. 6)" + which,
                       "mean +- one standard deviation over batches, per task and split", dir + "/bc/losses.png", {}});
  for (const std::string& g : gails) {
    r.figures.push_back({"GAIL training curves: " + g + which,
                         "the critic (its Wasserstein estimate, what it tells apart and what it sees), sampled and "
                         "held-out episodes, the TRPO step",
                         dir + "/" + g + "/curves.png", {}});
  }
}

/// Every held-out evaluation of one GAIL stage in every chain: its min-dist and
/// travel-time ratios over BC against the iteration, a line per training seed, as
/// `dir/NAME_held_out.png`. Returns the figure and, per chain, how far the last evaluated
/// iterate's ratios fall from best.pt's (the best held-out score).
std::pair<eval::ReportFigure, std::vector<std::string>> held_out_figure(const std::string& run_dir, const std::string& g,
                                                                       const std::vector<std::string>& chains) {
  eval::PlotPanel dist{"held-out min-dist ratio over BC: " + g, "iteration", "min-dist ratio", false, {}};
  eval::PlotPanel time{"held-out travel-time ratio over BC: " + g, "iteration", "travel-time ratio", false, {}};
  std::vector<std::string> notes;
  for (std::size_t k = 0; k < chains.size(); ++k) {
    const std::string csv = chains[k] + "/" + g + "/metrics.csv";
    if (!fs::exists(csv)) continue;
    const std::vector<std::vector<std::string>> table = read_csv_table(csv);
    const auto column = [&](const char* name) {
      const auto at = std::find(table.front().begin(), table.front().end(), name);
      return at == table.front().end() ? std::string::npos : std::size_t(at - table.front().begin());
    };
    const std::size_t it = column("iteration"), d = column("eval_min_dist_ratio"), t = column("eval_travel_time_ratio"),
                      score = column("eval_score");
    if (it == std::string::npos || d == std::string::npos || t == std::string::npos || score == std::string::npos) {
      continue;
    }
    // one colour per training seed, from a fixed palette
    static const double kPalette[][3] = {{0.84, 0.15, 0.16}, {0.12, 0.47, 0.71}, {0.17, 0.63, 0.17},
                                         {0.58, 0.40, 0.74}, {1.00, 0.50, 0.05}, {0.55, 0.34, 0.29}};
    const double* c = kPalette[k % 6];
    const std::string name = chains.size() > 1 ? fmt::format("training seed {}", k + 1) : g;
    eval::Series ds{name, c[0], c[1], c[2], {}, {}, {}}, ts = ds;
    std::size_t best = 0, last = 0;
    double best_score = -1e300;
    for (std::size_t row = 1; row < table.size(); ++row) {
      if (table[row][d].empty() || table[row][t].empty() || table[row][score].empty()) continue;
      const auto number = [&](std::size_t c) {
        const std::string& f = table[row][c];
        char* end = nullptr;
        const double v = std::strtod(f.c_str(), &end);
        if (end == f.c_str() || *end != '\0') {
          throw Error(csv + ": line " + std::to_string(row + 1) + ": " + table.front()[c] + " '" + f +
                      "' is not a number");
        }
        return v;
      };
      ds.x.push_back(number(it)), ts.x.push_back(number(it));
      ds.mean.push_back(number(d)), ts.mean.push_back(number(t));
      if (number(score) > best_score) best_score = number(score), best = ds.x.size() - 1;
      last = ds.x.size() - 1;
    }
    if (ds.x.empty()) continue;
    notes.push_back(fmt::format("{}{}: the last held-out evaluation (iteration {:.0f}) keeps a min-dist ratio of {:.3f} "
                                "and a travel-time ratio of {:.3f}; the best (iteration {:.0f}) {:.3f} and {:.3f}",
                                g, chains.size() > 1 ? fmt::format(", training seed {}", k + 1) : "", ds.x[last],
                                ds.mean[last], ts.mean[last], ds.x[best], ds.mean[best], ts.mean[best]));
    dist.series.push_back(std::move(ds));
    time.series.push_back(std::move(ts));
  }
  const std::string png = run_dir + "/" + g + "_held_out.png";
  if (!dist.series.empty()) eval::write_line_plot(png, {dist, time}, 2);
  return {{"Every held-out evaluation of " + g + (chains.size() > 1 ? ", all training seeds" : ""),
           "the ratios of each evaluated checkpoint (GAIL's held-out seeds, never the test seeds) over BC's; best.pt is "
           "the one of the best held-out score, the last point is the last evaluated iterate",
           png, {}},
          notes};
}

void build_pipeline_report(const std::string& run_dir) {
  const StageLog log(run_dir + "/stages.json", false);
  const json& stages = log.data().at("stages");
  eval::RunReport r;
  r.title = "socnav run " + fs::path(run_dir).filename().string();
  r.software_version = log.data().value("software", software_version());
  if (log.data().contains("preset")) {
    const std::string preset = log.data().value("preset", "");
    // the quick preset's numbers are a first look, not the paper's scale
    r.facts.push_back({"preset", preset == "quick" ? "quick: a small scale for a first look (60 GAIL iterations, 5 "
                                                     "held-out seeds); the paper's is --preset paper (docs/results.md)"
                                                   : preset});
  }
  const std::vector<std::string> gails = gail_stages(log.data());
  // a run of `--seeds N`: its chains' stages in seed_K, the evaluation over all of them here
  const int training_seeds = log.data().value("training_seeds", 0);
  std::vector<std::string> chains;
  for (int k = 1; k <= training_seeds; ++k) chains.push_back(run_dir + "/seed_" + std::to_string(k));
  if (chains.empty()) chains.push_back(run_dir);
  double total = 0;
  for (std::size_t k = 0; k < chains.size() && training_seeds > 0; ++k) {
    const std::string chain_log = chains[k] + "/stages.json";
    if (fs::exists(chain_log)) total += add_stage_times(r, StageLog(chain_log, false), fmt::format("seed {}: ", k + 1));
  }
  total += add_stage_times(r, log, "");
  r.facts.push_back({"stages in all", seconds_text(total)});
  if (training_seeds > 0) r.facts.push_back({"training seeds", std::to_string(training_seeds)});
  for (std::size_t k = 0; k < chains.size(); ++k) {
    add_training_figures(r, chains[k], gails, training_seeds > 0 ? fmt::format(", training seed {}", k + 1) : "");
  }
  std::vector<std::string> held_out_notes;
  for (const std::string& g : gails) {
    auto [figure, notes] = held_out_figure(run_dir, g, chains);
    r.figures.push_back(std::move(figure));
    held_out_notes.insert(held_out_notes.end(), notes.begin(), notes.end());
  }
  std::vector<std::string> stated;
  for (const std::string& g : gails) stated.insert(stated.end(), {g, g + "_last"});
  add_evaluation(r, run_dir + "/eval", stated);
  r.outcome.insert(r.outcome.end(), held_out_notes.begin(), held_out_notes.end());
  for (const std::string& chain : chains) {
    for (const std::string& g : gails) {
      const std::string best = chain + "/" + g + "/best.pt";
      if (fs::exists(best) && learn::read_checkpoint_meta(best).best_epoch == 0) {
        r.outcome.push_back((training_seeds > 0 ? best : g + "'s best.pt") +
                            " is the BC start: no GAIL iteration beat it on its held-out seeds.");
      }
    }
  }
  if (log.data().contains("preset_text")) r.texts.push_back({"pipeline preset", log.data().value("preset_text", "")});
  for (const std::string& name : stage_names(log.data())) {
    if (stages.contains(name)) r.texts.push_back({"stage " + name, stages.at(name).value("config", "")});
  }
  eval::write_report_page(run_dir + "/report.html", r);
}

/// A folder of `socnav evaluate`: every policy but the reference and the baselines is
/// stated against the reference, and the file behind each policy name is listed.
void build_evaluation_report(const std::string& eval_dir) {
  const json summary = eval::read_evaluation_summary(eval_dir + "/summary.json");
  eval::RunReport r;
  r.title = "socnav evaluation " + fs::path(eval_dir).filename().string();
  r.software_version = software_version();
  const std::string reference = summary.value("reference_policy", "");
  // policy name -> the file behind it (a summary from before sources were recorded has none)
  const json sources = summary.value("sources", json::object());
  std::vector<std::string> stated;
  for (const std::string& p : summary.value("policies", std::vector<std::string>{})) {
    if (sources.contains(p)) {
      const std::string source = sources.at(p).get<std::string>();
      r.facts.push_back({"policy " + p, source == p ? "built in" : source});
    }
    if (p != reference && p != "expert" && p != "straight" && p != "untrained") stated.push_back(p);
  }
  add_evaluation(r, eval_dir, stated);
  eval::write_report_page(eval_dir + "/report.html", r);
}

}  // namespace

void build_report(const std::string& dir) {
  try {
    if (fs::exists(dir + "/stages.json")) return build_pipeline_report(dir);
    if (fs::exists(dir + "/summary.json")) return build_evaluation_report(dir);
  } catch (const json::exception& e) {
    // a summary or log edited by hand: a field missing or of another type
    throw Error(dir + ": its summary.json or stages.json has an unexpected shape (" + e.what() + ")");
  }
  throw Error(dir +
              ": neither a run folder of `socnav pipeline` (no stages.json) nor an evaluation folder of "
              "`socnav evaluate` (no summary.json)");
}

namespace {

/// One run of the pipeline: the preset's files, the run folder and its log. Each stage
/// returns the token the stages after it fingerprint.
struct PipelineRun {
  const GlobalOptions& global;
  std::string preset_path, out, data;
  PipelinePreset preset;
  std::string collect_path, bc_path;
  /// GAIL's demonstrations: their collection preset (empty: GAIL reads BC's data set) and file.
  std::string gail_collect_path, gail_data;
  std::vector<std::string> gail_paths, gail_names;
  std::string world;            ///< the text of every file of the configs folders the worlds are made of
  std::optional<StageLog> log;  ///< opened once the presets are checked: a bad one leaves no folder behind
  /// `socnav pipeline --seeds`: chain seed K runs every stage with its config's seed + K - 1
  /// (absent: the configs' seeds, as chain seed 1).
  std::optional<std::uint64_t> chain_seed;

  /// A stage's seed: its config's, moved by the chain seed.
  std::optional<std::uint64_t> seed_of(std::uint64_t own) const {
    if (!chain_seed) return std::nullopt;
    return own + *chain_seed - 1;
  }

  PipelineRun(const GlobalOptions& g, const std::string& preset_name, const std::string& out_dir,
              std::optional<std::uint64_t> chain = std::nullopt)
      : global(g),
        preset_path(sim::ConfigPaths{g.configs_dir}.resolve("pipeline", preset_name)),
        out(out_dir),
        data(out_dir + "/expert.h5"),
        preset(load_preset(preset_path)),
        chain_seed(chain) {
    const sim::ConfigPaths paths{global.configs_dir};
    collect_path = paths.resolve("collect", preset.collect);
    bc_path = paths.resolve("train", preset.bc);
    gail_data = data;
    if (!preset.gail_collect.empty()) {
      gail_collect_path = paths.resolve("collect", preset.gail_collect);
      check_input_file(gail_collect_path, "the gail_collect preset of " + preset_path);
      gail_data = out_dir + "/expert_gail.h5";
    }
    for (const std::string& gail : preset.gail) gail_paths.push_back(paths.resolve("train", gail));
    for (const auto& [what, path] : {std::pair{"collect", collect_path}, {"bc", bc_path}}) {
      check_input_file(path, std::string("the ") + what + " preset of " + preset_path);
    }
    for (const std::string& path : gail_paths) check_input_file(path, "a gail preset of " + preset_path);
    gail_names = gail_stage_names(gail_paths, preset_path);
    world = world_text(global.configs_dir);
    check_output_folder(out);
    fs::create_directories(out);
    log.emplace(out + "/stages.json", true);
    log->again = "socnav pipeline --preset " + preset_name + " --out " + out;
    if (chain_seed) log->root()["chain_seed"] = *chain_seed;
    log->root()["preset"] = preset_name;
    log->root()["preset_text"] = preset.source;
    log->root()["software"] = software_version();
    log->root()["gail_stages"] = gail_names;
  }

  std::string collect() { return collect_into("collect", collect_path, data); }

  /// GAIL's own demonstrations, when the preset names a collection for them; else what
  /// `collect` made.
  std::string collect_gail(const std::string& made_collect) {
    return gail_collect_path.empty() ? made_collect : collect_into("collect_gail", gail_collect_path, gail_data);
  }

  std::string collect_into(const std::string& stage, const std::string& config, const std::string& file) {
    const std::optional<std::uint64_t> seed = seed_of(config_seed(config));
    const std::string text = config_text_with_seed(config, seed);
    return run_stage(*log, stage, fingerprint({"collect", text + referenced_text(config), world}), {file}, text,
                     file + ".partial", [&](bool resume) {
                       collect_dataset(global, CollectRequest{config, file, resume, !resume, 0, seed});
                     });
  }

  std::string bc(const std::string& made_collect) {
    const std::optional<std::uint64_t> seed = seed_of(config_seed(bc_path));
    const std::string text = config_text_with_seed(bc_path, seed);
    return run_stage(*log, "bc", fingerprint({"bc", text + referenced_text(bc_path), made_collect}),
                     run_outputs(out + "/bc", "losses.png"), text, out + "/bc/last.pt", [&](bool resume) {
                       train_behavior_cloning(
                           TrainBcRequest{bc_path, data, out + "/bc", resume, !resume, std::nullopt, seed});
                     });
  }

  /// Each GAIL stage from the BC start, its critic on `made_demos` (GAIL's demonstrations).
  std::vector<std::string> gail(const std::string& made_demos, const std::string& made_bc) {
    std::vector<std::string> made;
    for (std::size_t k = 0; k < gail_paths.size(); ++k) {
      const std::string dir = out + "/" + gail_names[k];
      const std::optional<std::uint64_t> seed = seed_of(config_seed(gail_paths[k]));
      const std::string text = config_text_with_seed(gail_paths[k], seed);
      made.push_back(run_stage(
          *log, gail_names[k], fingerprint({"gail", text + referenced_text(gail_paths[k]), world, made_demos, made_bc}),
          run_outputs(dir, "curves.png"), text, dir + "/last.pt", [&](bool resume) {
            train_gail(global, TrainGailRequest{{gail_paths[k], gail_data, dir, resume, !resume, std::nullopt, seed},
                                                out + "/bc/best.pt"});
          }));
    }
    return made;
  }

  /// BC and every GAIL stage beside the preset's baselines, on the test and randomized seeds.
  std::string evaluate(const std::string& made_bc, const std::vector<std::string>& made_gail) {
    std::vector<std::string> made{made_bc};
    made.insert(made.end(), made_gail.begin(), made_gail.end());
    return evaluate_stage(*log, {out}, made);
  }

  /// The evaluation stage of the run folders `chains` (one: this run; several: the chain
  /// seeds of `--seeds`, each stage a method over them), into out/eval.
  std::string evaluate_stage(StageLog& stage_log, const std::vector<std::string>& chains,
                             const std::vector<std::string>& made) {
    EvaluateRequest e;
    for (const std::string& c : chains) e.policies.push_back("bc=" + c + "/bc/best.pt");
    // each GAIL stage's best.pt (picked on its held-out seeds) and its last iterate beside it
    for (const std::string& g : gail_names) {
      for (const std::string& c : chains) e.policies.push_back(g + "=" + c + "/" + g + "/best.pt");
      for (const std::string& c : chains) e.policies.push_back(g + "_last=" + c + "/" + g + "/last.pt");
    }
    e.policies.insert(e.policies.end(), preset.baselines.begin(), preset.baselines.end());
    e.scenarios = preset.scenarios;
    e.out = out + "/eval";
    e.seeds = preset.seeds;
    e.threads = preset.threads;
    e.force = true;
    std::string scenarios_text;
    for (const std::string& s : preset.scenarios) scenarios_text += s + " ";
    std::string text = fmt::format("policies: bc, {}, {}\nlast iterates: {}_last\nseeds: {}\nscenarios: [{}]\n",
                                   fmt::join(gail_names, ", "), fmt::join(preset.baselines, ", "),
                                   fmt::join(gail_names, "_last, "), preset.seeds, scenarios_text);
    if (chains.size() > 1) text += fmt::format("training seeds: {}\n", chains.size());
    std::vector<std::string> inputs{"evaluate", text + referenced_text(preset_path), world};
    inputs.insert(inputs.end(), made.begin(), made.end());
    std::vector<std::string> outputs{e.out + "/summary.json", e.out + "/episodes.csv"};
    if (e.seeds > 0) outputs.insert(outputs.end(), {e.out + "/random/summary.json", e.out + "/random/episodes.csv"});
    return run_stage(stage_log, "evaluate", fingerprint(inputs), outputs, text, "",
                     [&](bool) { evaluate_policies(global, e); });
  }

  void report(const std::string& made_collect, const std::string& made_bc, const std::string& made_eval,
              const std::vector<std::string>& made_gail) {
    std::vector<std::string> inputs{"report", made_collect, made_bc, made_eval, preset.source};
    inputs.insert(inputs.end(), made_gail.begin(), made_gail.end());
    run_stage(*log, "report", fingerprint(inputs), {out + "/report.html"}, "", "", [&](bool) { build_report(out); });
  }
};

}  // namespace

/// `--seeds N`: the chain (collect, BC, GAIL) N times into OUT/seed_K, chain seed K moving
/// every stage's seed by K - 1 (seed_1 is the plain run), then one evaluation of them all
/// in OUT/eval, BC and each GAIL stage a method over the N training seeds, and the report.
void run_pipeline_seeds(const GlobalOptions& global, const std::string& preset_name, const std::string& out,
                        int seeds) {
  const auto start = Clock::now();
  std::vector<std::string> chains, made;
  for (int k = 1; k <= seeds; ++k) {
    chains.push_back(out + "/seed_" + std::to_string(k));
    spdlog::info("pipeline: training seed {} of {} -> {}", k, seeds, chains.back());
    PipelineRun run(global, preset_name, chains.back(), std::uint64_t(k));
    run.log->again = "socnav pipeline --preset " + preset_name + " --seeds " + std::to_string(seeds) + " --out " + out;
    const std::string made_collect = run.collect();
    const std::string made_demos = run.collect_gail(made_collect);
    made.push_back(run.bc(made_collect));
    for (const std::string& g : run.gail(made_demos, made.back())) made.push_back(g);
  }
  // the run folder's own log holds the stages over all training seeds
  PipelineRun all(global, preset_name, out);
  all.log->root()["training_seeds"] = seeds;
  all.log->again = "socnav pipeline --preset " + preset_name + " --seeds " + std::to_string(seeds) + " --out " + out;
  const std::string made_eval = all.evaluate_stage(*all.log, chains, made);
  std::vector<std::string> inputs{"report", made_eval, all.preset.source};
  inputs.insert(inputs.end(), made.begin(), made.end());
  run_stage(*all.log, "report", fingerprint(inputs), {out + "/report.html"}, "", "", [&](bool) { build_report(out); });
  spdlog::info("pipeline: {} training seeds done in {} -> {}/report.html", seeds, seconds_text(seconds_since(start)),
               out);
}

void run_pipeline(const GlobalOptions& global, const std::string& preset_name, const std::string& out, int seeds) {
  if (seeds > 0) return run_pipeline_seeds(global, preset_name, out, seeds);
  const auto start = Clock::now();
  PipelineRun run(global, preset_name, out);
  const std::string made_collect = run.collect();
  const std::string made_demos = run.collect_gail(made_collect);
  const std::string made_bc = run.bc(made_collect);
  const std::vector<std::string> made_gail = run.gail(made_demos, made_bc);
  run.report(made_collect, made_bc, run.evaluate(made_bc, made_gail), made_gail);
  spdlog::info("pipeline: done in {} -> {}/report.html", seconds_text(seconds_since(start)), out);
}

void add_pipeline_command(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::string preset = "quick", out;
    int seeds = 0;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("pipeline", learning_command_description("pipeline"));
  cmd->add_option("--preset", o->preset, "quick, paper, obstacles, ablations, plain_bc (configs/pipeline/) or a YAML file")->capture_default_str();
  cmd->add_option("--out", o->out, "run folder (stages whose output is there and up to date are skipped)")->required();
  cmd->add_option("--seeds", o->seeds,
                  "training seeds, 1 to 100: the chain (collect, BC, GAIL) once per seed into OUT/seed_K, every "
                  "stage's seed moved by K - 1, evaluated together, each method over its seeds (default: one run "
                  "in OUT)")
      ->check(CLI::Range(1, 100));
  cmd->callback([o, &global] { run_pipeline(global, o->preset, o->out, o->seeds); });

  auto dir = std::make_shared<std::string>();
  auto* report = app.add_subcommand("report", learning_command_description("report"));
  report
      ->add_option("dir", *dir,
                   "a run folder of pipeline (with stages.json) or an evaluation folder of evaluate "
                   "(with summary.json)")
      ->required();
  report->callback([dir] {
    build_report(*dir);
    spdlog::info("report: {}/report.html", *dir);
  });
}

}  // namespace socnav::app
