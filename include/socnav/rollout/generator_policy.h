#pragma once
/// @file
/// Generator policies (LibTorch in this header alone; policy.h has none): from a
/// checkpoint, untrained, or from a generator in memory (GAIL samples with the policy it
/// is training).

#include <memory>
#include <string>

#include "socnav/learn/generator.h"
#include "socnav/rollout/policy.h"

namespace socnav::rollout {

std::unique_ptr<Policy> make_generator_policy(const std::string& checkpoint, const PolicyOptions& options);
std::unique_ptr<Policy> make_untrained_generator(const PolicyOptions& options);
/// A TorchScript policy trained outside socnav (learn/torchscript.h), deciding a block of
/// frames in one call; deterministic (refused with `options.stochastic`).
std::unique_ptr<Policy> make_torchscript_policy(const std::string& path, const PolicyOptions& options);
/// Drives with a copy of `model`'s current parameters (later changes to `model` do not reach
/// it). With `keep_features` each batched step keeps its trunk features
/// (`Policy::image_features`, StepRecord::image_features): GAIL reads them instead of
/// passing the frames through the same trunk again.
std::unique_ptr<Policy> make_generator_policy(const learn::Generator& model, const std::string& name, bool stochastic,
                                              bool keep_features = false);

}  // namespace socnav::rollout
