#include <malloc.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <exception>
#include <iostream>

#include "commands.h"
#include "socnav/core/error.h"

int main(int argc, char** argv) {
  using namespace socnav::app;
  // LibTorch allocates and frees its activation buffers on every training step; by
  // default glibc hands such blocks back to the kernel and faults them in again, which
  // tripled the time of a behavior cloning epoch here (8.7 s against 2.6 s). Keep them.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
  CLI::App app{"socnav: socially compliant navigation from raw depth, by imitation of the social force model"};
  app.require_subcommand(1);
  GlobalOptions global;
  const char* env_configs = std::getenv("SOCNAV_CONFIGS");
  global.configs_dir = env_configs ? env_configs : SOCNAV_DEFAULT_CONFIGS;
  app.add_option("--configs", global.configs_dir, "folder with sim/, platforms/ and scenarios/ (env SOCNAV_CONFIGS)")
      ->capture_default_str();
  add_scenarios_command(app, global);
  add_simulate_command(app, global);
  add_demo_command(app, global);
  add_render_command(app, global);
  add_collect_command(app, global);
  add_dataset_command(app, global);
  add_train_bc_command(app, global);
  add_model_command(app, global);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const socnav::Error& e) {
    std::cerr << "socnav: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "socnav: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
