#pragma once
// What socnav and socnav-learn share: the root options, the check of command names and
// the mapping of errors to exit codes.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "commands.h"
#include "socnav/core/version.h"

namespace socnav::app {

/// A command listed in socnav's help with its one-line description.
struct CommandSummary {
  const char* name;
  const char* description;
};

/// The commands that need LibTorch. They live in socnav-learn: loading LibTorch took
/// 0.6-1 s, which socnav spent on every command before, `--help` included.
const std::vector<CommandSummary>& learning_commands();
bool is_learning_command(const std::string& name);

/// A learning command's description from that list (a name not in it is a logic error).
const char* learning_command_description(const std::string& name);

/// The root of either executable: its description, `--configs` (accepted before or after
/// the command) and `--version`. Call before adding the commands, which inherit the
/// acceptance of root options after them.
void add_global_options(CLI::App& app, GlobalOptions& global);

/// The command that argv names: its first argument that is not an option, skipping the
/// value of `--configs`. Empty when there is none, or when `--help` or `--version` comes
/// first (they then concern the root).
std::string chosen_command(int argc, const char* const* argv);

/// Parses argv, which runs the chosen command; returns the exit code of exit_code_of, or
/// 2 for a bad command line (with the nearest command when a command name is mistyped).
int parse_and_run(CLI::App& app, int argc, char** argv);

/// The commands that run across MPI ranks (`mpirun -np N socnav COMMAND`).
bool spans_ranks(const std::string& command);

/// Runs `run` (which parses argv and runs the command) on every rank of an MPI launch,
/// or alone without one: opens the MPI session into `global.ranks`, refuses a command
/// that does not span ranks, keeps the progress log to rank 0, and ends every rank when
/// one fails, so none waits forever for it.
int run_on_ranks(int* argc, char*** argv, GlobalOptions& global, const std::function<int()>& run);

/// Under mpirun, warns (on every rank) when this rank may run on fewer cores than its
/// `threads`: mpirun binds each rank to one core by default for 2 ranks (a socket for
/// more), and a rank's threads then share that core.
void warn_if_bound(const dist::Communicator& ranks, int threads, const std::string& command);

/// The options train-bc and train-gail share, into `request`: --config (a preset name,
/// which the command resolves), --data, --out, --threads, --resume, --force. `data` and
/// `out` describe the data set and the run folder, `resume_adds` what a resumed run may be
/// given more of ("epochs").
void add_training_options(CLI::App& cmd, TrainingRequest& request, const std::string& data, const std::string& out,
                          const std::string& resume_adds);

/// Runs work and returns its exit code; an exception becomes one line on stderr and
/// exit code 130 (socnav::Interrupted), 2 (socnav::Error) or 3 (anything else).
int exit_code_of(const std::function<int()>& work);

/// main's last step: a failed command's process leaves at once, its output flushed,
/// without the libraries' exit handlers, which may trip over what the failure left (HDF5,
/// closing a file whose write had failed, crashed after the one-line message).
int leave_with(int code);

}  // namespace socnav::app
