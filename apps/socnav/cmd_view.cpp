#include <spdlog/spdlog.h>

#include <iostream>

#include "commands.h"
#include "interrupt.h"
#include "socnav/core/io.h"
#include "socnav/core/output.h"
#include "socnav/view/server.h"

namespace socnav::app {

namespace {

struct ViewRequest {
  std::string run, host = "127.0.0.1", export_file;
  std::vector<std::string> episodes;
  int port = 8470;
  bool force = false;
};

void export_episodes(const view::EvaluatedRun& run, const ViewRequest& r) {
  if (r.episodes.empty()) throw Error("--export needs at least one --episode POLICY/SCENARIO/SEED to put in the page");
  check_output_file(r.export_file);
  refuse_to_replace(r.export_file, "a page", r.force);
  const std::string page = view::export_page(run, r.episodes);
  write_file_atomically(r.export_file, page);
  spdlog::info("view: {} episodes, {:.1f} MB -> {}", r.episodes.size(), page.size() / 1e6, r.export_file);
}

void serve_run(const view::EvaluatedRun& run, const ViewRequest& r) {
  const InterruptGuard interrupt("view: stopping");
  view::serve(
      run, {r.host, r.port},
      [&](int port) {
        // an IPv6 address stands in brackets in a URL (http://[::1]:8000/)
        const std::string host = r.host == "0.0.0.0"                     ? "this machine's address"
                                 : r.host.find(':') != std::string::npos ? "[" + r.host + "]"
                                                                         : r.host;
        const std::size_t n = run.episodes().size();
        std::cout << "socnav view: " << n << (n == 1 ? " episode of " : " episodes of ") << run.dir() << " at http://"
                  << host
                  << ":" << port << "/ (Ctrl-C stops)" << std::endl;
        if (r.host != "127.0.0.1" && r.host != "localhost" && r.host != "::1") {
          spdlog::warn("view: listening on {}: anyone who can reach it sees the run (there is no password)", r.host);
        }
      },
      [&] { return interrupt.requested(); });
}

}  // namespace

void add_view_command(CLI::App& app, const GlobalOptions& global) {
  auto r = std::make_shared<ViewRequest>();
  auto* cmd = app.add_subcommand("view", "watch evaluated episodes in the browser: map, the robot's camera, actions");
  cmd->add_option("run", r->run,
                  "an evaluation folder (summary.json), a run folder holding eval/, or one trajectory file (.json) "
                  "of simulate or evaluate")
      ->required();
  cmd->add_option("--port", r->port, "port to listen on, 0 for any free one")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  cmd->add_option("--host", r->host, "address to listen on (loopback unless you say otherwise)")->capture_default_str();
  cmd->add_option("--export", r->export_file, "write one self-contained page of the --episode(s) instead of serving");
  cmd->add_option("--episode", r->episodes, "POLICY/SCENARIO/SEED to export (repeatable)");
  cmd->add_flag("--force", r->force, "replace the --export file");
  cmd->callback([r, &global] {
    if (!r->episodes.empty() && r->export_file.empty()) throw Error("--episode is for --export: add --export FILE.html");
    const view::EvaluatedRun run(r->run, global.configs_dir);
    if (r->export_file.empty()) {
      serve_run(run, *r);
    } else {
      export_episodes(run, *r);
    }
  });
}

}  // namespace socnav::app
