// socnav-learn: the commands that need LibTorch, which socnav hands over to it.

#include <malloc.h>

#include "commands.h"
#include "front_end.h"
#include "interrupt.h"

int main(int argc, char** argv) {
  using namespace socnav::app;
  InterruptGuard::install_process_handlers();
  // LibTorch allocates and frees its activation buffers on every training step; by
  // default glibc hands such blocks back to the kernel and faults them in again, which
  // tripled the time of a behavior cloning epoch here (8.7 s against 2.6 s). Keep them.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
  CLI::App app;
  GlobalOptions global;
  add_global_options(app, global);
  add_tour_command(app, global);
  add_train_bc_command(app, global);
  add_train_gail_command(app, global);
  add_pipeline_command(app, global);
  add_model_command(app, global);
  add_evaluate_command(app, global);
  add_export_command(app, global);
  return leave_with(run_on_ranks(&argc, &argv, global, [&] { return parse_and_run(app, argc, argv); }));
}
