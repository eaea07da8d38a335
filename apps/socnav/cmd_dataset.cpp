#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <limits>

#include "commands.h"
#include "socnav/core/config.h"
#include "socnav/core/error.h"
#include "socnav/data/dataset.h"
#include "socnav/sensors/image_io.h"
#include "socnav/sim/config.h"

namespace socnav::app {
namespace {

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0;
  std::int64_t n = 0;
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    sum += v;
    ++n;
  }
  std::string str() const { return n ? fmt::format("[{:8.3f}, {:8.3f}] mean {:8.3f}", lo, hi, sum / n) : "(none)"; }
};

void print_info(const std::string& path) {
  const data::DatasetReader reader(path);
  const data::DatasetReader::Columns c = reader.columns();
  const auto& attrs = reader.attributes();
  const std::vector<std::string> names = reader.scenario_names();
  std::cout << fmt::format("{}: {} pairs, images {} x {}\n", path, reader.size(), reader.shape().width,
                           reader.shape().height);
  if (const auto sw = attrs.find("software"); sw != attrs.end()) std::cout << "made by " << sw->second << "\n";
  for (const auto& [key, text] : attrs) {
    if (key.rfind("platform.", 0) != 0) continue;
    const sim::PlatformSpec p = sim::parse_platform(ConfigNode::parse(text, path + " (" + key + ")"));
    std::cout << "recorded on platform " << sim::platform_summary(p) << "\n";
  }
  if (!reader.complete()) {
    std::cout << "INCOMPLETE: an interrupted collection (only its finished episodes are here); the same "
                 "`socnav collect` command with --resume finishes it\n";
  }
  // counts per scenario x perspective x split
  std::cout << fmt::format("\n{:<24} {:>9} {:>9} {:>9} {:>9} {:>8}\n", "scenario", "robot", "pedest.", "train", "eval",
                           "episodes");
  const int scenarios = c.scenario.empty() ? 0 : *std::max_element(c.scenario.begin(), c.scenario.end()) + 1;
  for (int s = 0; s < scenarios; ++s) {
    std::int64_t robot = 0, ped = 0, train = 0, eval = 0;
    std::vector<std::int32_t> episodes;
    for (std::size_t i = 0; i < c.scenario.size(); ++i) {
      if (c.scenario[i] != s) continue;
      (c.perspective[i] == int(data::Perspective::Robot) ? robot : ped)++;
      (c.split[i] == int(data::Split::Eval) ? eval : train)++;
      if (episodes.empty() || episodes.back() != c.episode[i]) episodes.push_back(c.episode[i]);
    }
    const std::string name = s < int(names.size()) ? names[s] : std::to_string(s);
    std::cout << fmt::format("{:<24} {:>9} {:>9} {:>9} {:>9} {:>8}\n", name, robot, ped, train, eval, episodes.size());
  }
  // value ranges
  std::cout << "\n";
  const std::pair<const char*, const std::vector<std::array<float, 2>>*> vectors[] = {
      {"desired_force", &c.desired_force},
      {"social_force", &c.social_force},
      {"action", &c.action},
      {"velocity", &c.velocity}};
  for (const auto& [name, column] : vectors) {
    Range x, y;
    for (const auto& v : *column) x.add(v[0]), y.add(v[1]);
    std::cout << fmt::format("{:<14} x {}   y {}\n", name, x.str(), y.str());
  }
  Range depth;
  std::int64_t no_return = 0, pixels = 0;
  std::vector<data::Sample> batch;
  for (std::int64_t first = 0; first < reader.size(); first += 200) {
    reader.read_range(first, std::min<std::int64_t>(200, reader.size() - first), batch);
    for (const auto& sample : batch) {
      for (const float z : sample.depth) {
        ++pixels;
        if (z > 0) {
          depth.add(z);
        } else {
          ++no_return;
        }
      }
    }
  }
  std::cout << fmt::format("{:<14} {} m, no return {:.1f}% of pixels\n", "depth", depth.str(),
                           100.0 * no_return / std::max<std::int64_t>(pixels, 1));
}

}  // namespace

void add_dataset_command(CLI::App& app, const GlobalOptions&) {
  auto* cmd = app.add_subcommand("dataset", "inspect an expert data set");
  cmd->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  auto* info = cmd->add_subcommand("info", "counts per scenario, perspective and split, and value ranges");
  info->add_option("file", *file, "data set (.h5)")->required();
  info->callback([file] { print_info(*file); });

  struct Export {
    std::string file, out;
    std::int64_t index = 0;
  };
  auto ex = std::make_shared<Export>();
  auto* exp = cmd->add_subcommand("export", "write one pair's depth and RGB images as PNG");
  exp->add_option("file", ex->file, "data set (.h5)")->required();
  exp->add_option("--index", ex->index, "pair index")->required();
  exp->add_option("--out", ex->out, "output prefix: PREFIX_depth.png, PREFIX_depth_vis.png, PREFIX_rgb.png")
      ->required();
  exp->callback([ex] {
    const data::DatasetReader reader(ex->file);
    if (ex->index < 0 || ex->index >= reader.size()) {
      throw Error(ex->file + ": --index " + std::to_string(ex->index) + " is outside [0, " +
                  std::to_string(reader.size() - 1) + "]");
    }
    data::Sample s;
    reader.read(ex->index, s);
    const int w = reader.shape().width, h = reader.shape().height;
    const float far = std::max(1e-3f, *std::max_element(s.depth.begin(), s.depth.end()));
    sensors::write_depth_png(ex->out + "_depth.png", s.depth, w, h);
    sensors::write_depth_vis_png(ex->out + "_depth_vis.png", s.depth, w, h, std::max(3.5f, far));
    sensors::write_rgb_png(ex->out + "_rgb.png", s.rgb, w, h);
    std::cout << fmt::format(
        "pair {}: scenario {} episode {} step {} {} ({}) desired ({:.3f}, {:.3f}) social ({:.3f}, {:.3f}) action "
        "({:.3f}, {:.3f}) -> {}_{{depth,depth_vis,rgb}}.png\n",
        ex->index, s.scenario, s.episode, s.step, s.perspective == data::Perspective::Robot ? "robot" : "pedestrian",
        s.split == data::Split::Eval ? "eval" : "train", s.desired_force[0], s.desired_force[1], s.social_force[0],
        s.social_force[1], s.action[0], s.action[1], ex->out);
  });
}

}  // namespace socnav::app
