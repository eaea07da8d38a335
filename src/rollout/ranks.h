#pragma once
// Episode results as the byte blocks MPI ranks exchange.

#include <vector>

#include "socnav/dist/communicator.h"
#include "socnav/rollout/engine.h"

namespace socnav::rollout {

dist::Bytes pack_results(const std::vector<EpisodeResult>& results);
/// Throws socnav::Error on a block that is not what pack_results wrote.
std::vector<EpisodeResult> unpack_results(const dist::Bytes& block);

}  // namespace socnav::rollout
