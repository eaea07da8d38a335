#include "front_end.h"

#include <sched.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/core/output.h"
#include "socnav/core/text.h"

namespace socnav::app {
namespace {

// the option called name at level or, as root options fall through, at one of its parents
const CLI::Option* find_option(const CLI::App* level, const std::string& name) {
  for (; level != nullptr; level = level->get_parent()) {
    if (const CLI::Option* option = level->get_option_no_throw(name)) return option;
  }
  return nullptr;
}

std::vector<const CLI::App*> commands_of(const CLI::App& level) {
  return level.get_subcommands([](const CLI::App* c) { return !c->get_name().empty(); });
}

void print_commands(const std::vector<const CLI::App*>& commands) {
  std::size_t width = 0;
  for (const CLI::App* c : commands) width = std::max(width, c->get_name().size());
  std::cerr << "commands:\n";
  for (const CLI::App* c : commands) {
    std::cerr << "  " << std::left << std::setw(int(width) + 2) << c->get_name() << c->get_description() << "\n";
  }
}

// the command nearest to a mistyped word, if it is near enough to be what was meant
const CLI::App* nearest_command(const std::vector<const CLI::App*>& commands, const std::string& word) {
  std::vector<std::string> names;
  for (const CLI::App* c : commands) names.push_back(c->get_name());
  const std::string best = socnav::nearest_word(word, names);
  for (const CLI::App* c : commands) {
    if (c->get_name() == best) return c;
  }
  return nullptr;
}

// After a parse error: a word where a command belongs that names none, or a command that
// needs one of its own and got none, reported with the commands there. False for any other
// error, which CLI11 reports.
bool report_command_word(const CLI::App& root, const std::vector<std::string>& args) {
  const CLI::App* level = &root;
  std::string path;  // the commands so far, each followed by a space
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::vector<const CLI::App*> commands = commands_of(*level);
    if (commands.empty()) return false;  // the rest are the arguments of a command
    const std::string& arg = args[i];
    if (arg.size() > 1 && arg[0] == '-') {
      const std::size_t equals = arg.find('=');
      const CLI::Option* option = find_option(level, arg.substr(0, equals));
      if (option != nullptr && option->get_type_size() > 0 && equals == std::string::npos) ++i;  // skip its value
      continue;
    }
    const auto named =
        std::find_if(commands.begin(), commands.end(), [&](const CLI::App* c) { return c->get_name() == arg; });
    if (named == commands.end()) {
      std::cerr << "socnav: error: unknown command '" << path << arg << "'";
      if (path.empty() && arg == "demo") {
        // renamed so that one name means one thing: `make demo` is the pipeline's main job
        std::cerr << " (the tour is `socnav tour`; `make demo` runs `socnav pipeline --preset quick`)";
      } else if (const CLI::App* near = nearest_command(commands, arg)) {
        std::cerr << " (did you mean '" << path << near->get_name() << "'?)";
      }
      std::cerr << "\n";
      print_commands(commands);
      return true;
    }
    level = *named;
    path += arg + " ";
  }
  if (level->get_require_subcommand_min() == 0) return false;
  std::cerr << "socnav: error: missing command";
  if (!path.empty()) std::cerr << " after '" << path.substr(0, path.size() - 1) << "'";
  std::cerr << "\n";
  print_commands(commands_of(*level));
  return true;
}

// After a parse error: an option the command does not know (`--output`), reported with the
// nearest it knows, before CLI11's first complaint (often a required option "missing"
// because it was misspelt). False when every option is known.
bool report_unknown_option(const CLI::App& root, const std::vector<std::string>& args) {
  const CLI::App* level = &root;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.size() < 2 || arg[0] != '-') {
      const std::vector<const CLI::App*> commands = commands_of(*level);
      const auto named =
          std::find_if(commands.begin(), commands.end(), [&](const CLI::App* c) { return c->get_name() == arg; });
      if (named != commands.end()) level = *named;
      continue;
    }
    if (arg == "--") return false;
    const std::string name = arg.substr(0, arg.find('='));
    if (const CLI::Option* option = find_option(level, name)) {
      if (option->get_type_size() > 0 && name.size() == arg.size()) ++i;  // skip its value
      continue;
    }
    std::cerr << "socnav: error: unknown option '" << name << "'";
    std::vector<std::string> known;
    std::string best;
    for (const CLI::App* l = level; l != nullptr; l = l->get_parent()) {
      for (const CLI::Option* o : l->get_options()) {
        for (const std::string& long_name : o->get_lnames()) {
          known.push_back("--" + long_name);
          // a longer or shorter form of a known name (--output for --out) is what was meant
          if (best.empty() && (known.back().rfind(name, 0) == 0 || name.rfind(known.back(), 0) == 0))
            best = known.back();
        }
      }
    }
    if (best.empty()) best = socnav::nearest_word(name, known);
    if (!best.empty()) std::cerr << " (did you mean '" << best << "'?)";
    std::cerr << " (--help lists the options)\n";
    return true;
  }
  return false;
}

}  // namespace

const std::vector<CommandSummary>& learning_commands() {
  // the one list: socnav's help and hand-off, and each command's own definition, read it
  static const std::vector<CommandSummary> commands{
      {"tour",
       "a one-minute tour without GAIL: the expert on every scenario, a data set, behavior cloning, its "
       "evaluation (not `make demo`, which runs the pipeline)"},
      {"train-bc", "behavior cloning of the generator from the expert data set"},
      {"train-gail", "GAIL from a behavior-cloning start: Wasserstein critic and TRPO"},
      {"pipeline", "the main job (make demo runs it): data set, BC, GAIL, evaluation and report page in one command"},
      {"report", "rebuild a pipeline run's report.html from its folder"},
      {"model", "the generator network"},
      {"evaluate", "drive the robot with policies on the test seeds and measure them"},
      {"export", "write a policy file for a robot (policy.socnav) from a checkpoint"},
  };
  return commands;
}

const char* learning_command_description(const std::string& name) {
  for (const CommandSummary& c : learning_commands()) {
    if (c.name == name) return c.description;
  }
  throw std::logic_error("no learning command '" + name + "' in learning_commands()");
}

bool is_learning_command(const std::string& name) {
  const std::vector<CommandSummary>& commands = learning_commands();
  return std::any_of(commands.begin(), commands.end(), [&](const CommandSummary& c) { return c.name == name; });
}

void add_global_options(CLI::App& app, GlobalOptions& global) {
  app.description("socnav: socially compliant navigation from raw depth, by imitation of the social force model");
  app.require_subcommand(1);
  // commands added later inherit this: a root option they do not know, such as
  // --configs, may follow them
  app.fallthrough();
  const char* env_configs = std::getenv("SOCNAV_CONFIGS");
  global.configs_dir = env_configs ? env_configs : SOCNAV_DEFAULT_CONFIGS;
  app.add_option("--configs", global.configs_dir, "folder with sim/, platforms/ and scenarios/ (env SOCNAV_CONFIGS)")
      ->capture_default_str();
  app.set_version_flag("--version", software_version(), "print the version and exit");
}

std::string chosen_command(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--configs") {
      ++i;
    } else if (arg == "-h" || arg == "--help" || arg == "--version") {
      return "";
    } else if (arg.empty() || arg[0] != '-') {
      return arg;
    }
  }
  return "";
}

int parse_and_run(CLI::App& app, int argc, char** argv) {
  return exit_code_of([&] {
    try {
      app.parse(argc, argv);
      return 0;
    } catch (const CLI::ParseError& e) {
      if (e.get_exit_code() == 0) return app.exit(e);  // --help or --version
      // one line, as every other bad input
      const std::vector<std::string> args(argv + 1, argv + argc);
      if (!report_command_word(app, args) && !report_unknown_option(app, args)) {
        std::cerr << "socnav: error: " << e.what() << " (--help lists the options)\n";
      }
      return 2;
    }
  });
}

bool spans_ranks(const std::string& command) {
  return command == "collect" || command == "evaluate" || command == "train-gail";
}

int run_on_ranks(int* argc, char*** argv, GlobalOptions& global, const std::function<int()>& run) {
  std::optional<dist::Session> session;
  if (const int code = exit_code_of([&] { return session.emplace(argc, argv), 0; }); code != 0) return code;
  global.ranks = session->world();
  const dist::Communicator& ranks = global.ranks;
  if (ranks.size() > 1) {
    const std::string command = chosen_command(*argc, *argv);
    if (!command.empty() && !spans_ranks(command)) {
      if (ranks.is_root()) {
        std::cerr << "socnav: error: '" << command
                  << "' runs on one process; of the commands only collect, evaluate and train-gail run across MPI "
                     "ranks: start it without mpirun\n";
      }
      return 2;
    }
    if (!ranks.is_root()) spdlog::set_level(spdlog::level::warn);
  }
  const int code = run();
  // an interruption stops every rank at the same point (the commands agree on it); any
  // other failure may leave the other ranks waiting for this one
  if (code != 0 && code != 130 && ranks.size() > 1) ranks.abort(code);
  return code;
}

std::string config_text_with_seed(const std::string& path, const std::optional<std::uint64_t>& seed) {
  check_input_file(path, "a config");
  const std::string text = read_file(path);
  return seed ? with_seed(text, *seed, "the chain seed's (socnav pipeline --seeds)") : text;
}

void warn_if_bound(const dist::Communicator& ranks, int threads, const std::string& command) {
  if (ranks.size() == 1) return;
  cpu_set_t cores;
  if (sched_getaffinity(0, sizeof cores, &cores) != 0) return;
  const int usable = CPU_COUNT(&cores);
  if (usable >= threads) return;
  spdlog::warn(
      "{}: rank {} may use {} core{} for its {} threads (mpirun binds ranks to cores): start mpirun with "
      "--bind-to none, or --map-by slot:PE={} to give each rank {} cores",
      command, ranks.rank(), usable, usable == 1 ? "" : "s", threads, threads, threads);
}

void add_training_options(CLI::App& cmd, TrainingRequest& request, const std::string& data, const std::string& out,
                          const std::string& resume_adds) {
  cmd.add_option("--config", request.config_path, "training preset name (configs/train/) or YAML file")->required();
  cmd.add_option("--data", request.data, data)->required();
  cmd.add_option("--out", request.out, out)->required();
  cmd.add_option_function<int>(
      "--threads", [&request](int threads) { request.threads = threads; },
      "worker threads, 1 to 256 (default: the config's)");
  cmd.add_flag("--resume", request.resume, "continue the run in --out (it may be given more " + resume_adds + ")");
  cmd.add_flag("--force", request.force, "remove the run files in --out and start over");
}

int leave_with(int code) {
  if (code == 0) return 0;
  spdlog::shutdown();
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  std::_Exit(code);
}

int exit_code_of(const std::function<int()>& work) {
  try {
    return work();
  } catch (const Interrupted& e) {
    std::cerr << "socnav: interrupted: " << e.what() << "\n";
    return 130;
  } catch (const Error& e) {
    std::cerr << "socnav: error: " << e.what() << "\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // a path the user gave that the system refuses: a symlink loop, a name too long, a
    // read-only folder
    const std::string path = e.path1().empty() ? "" : e.path1().string() + ": ";
    std::cerr << "socnav: error: " << path << e.code().message() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "socnav: error: out of memory\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "socnav: internal error: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace socnav::app
