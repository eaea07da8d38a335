#pragma once
// The generator policies, apart so that only their file includes LibTorch.

#include <memory>
#include <string>

#include "socnav/rollout/policy.h"

namespace socnav::rollout {

std::unique_ptr<Policy> make_generator_policy(const std::string& checkpoint, const PolicyOptions& options);
std::unique_ptr<Policy> make_untrained_generator(const PolicyOptions& options);

}  // namespace socnav::rollout
