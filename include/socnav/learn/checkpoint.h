#pragma once
/// @file
/// Checkpoints of the generator: parameters, optimizer state and what made them
/// (configuration text, data set fingerprint, epoch, loss history), in one file written
/// atomically: LibTorch's archive behind a header and a checksum (core/sectioned_file.h).
/// Loading verifies the checksum before LibTorch reads a byte, then the model's shape and
/// every weight's type and finiteness, and throws socnav::Error on a corrupt, foreign or
/// mismatched file.

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "socnav/learn/checkpoint_meta.h"
#include "socnav/learn/generator.h"

namespace socnav::learn {

/// What a trainer keeps beside the generator in the same file (GAIL: its critic, value
/// network and their optimizers), written and read under the trainer's own keys.
using ExtraWriter = std::function<void(torch::serialize::OutputArchive&)>;
using ExtraReader = std::function<void(torch::serialize::InputArchive&)>;

void save_checkpoint(const std::string& path, Generator& model, torch::optim::Optimizer* optimizer,
                     const CheckpointMeta& meta, const ExtraWriter& extra = {});

/// Loads parameters (and the optimizer's state when given) into `model`, which must have
/// the checkpoint's shape; returns the metadata.
/// `extra` reads what `save_checkpoint`'s `extra` wrote; a missing or misfitting entry is an error naming the file.
CheckpointMeta load_checkpoint(const std::string& path, Generator& model, torch::optim::Optimizer* optimizer,
                               const ExtraReader& extra = {});

/// Loads `module`'s parameters from `archive` (of the file `path`): each must have the
/// shape and type the module has, and be finite, or socnav::Error names the weight.
void load_module(torch::nn::Module& module, torch::serialize::InputArchive& archive, const std::string& path);

/// A new generator built and loaded from a checkpoint.
Generator load_generator(const std::string& path);

}  // namespace socnav::learn
