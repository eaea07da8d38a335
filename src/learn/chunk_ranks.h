#pragma once
// Chunked work across MPI ranks. Rank r computes the chunks c with c mod N == r; every
// rank then receives every chunk's tensors and sums them in chunk order, as one process
// does: the sums are bit for bit those of one process, for any rank and thread count.
// (MPI_Allreduce would add the ranks' partial sums in an order MPI chooses, and
// floating-point addition depends on the order.)

#include <torch/torch.h>

#include <vector>

namespace socnav::dist {
class Communicator;
}

namespace socnav::learn {

/// The chunks of [0, chunks) this rank computes (all of them when `ranks` is null).
std::vector<int> owned_chunks(int chunks, const dist::Communicator* ranks);

/// Fills every chunk's entry of `per_chunk` on every rank from the rank that owns it
/// (each rank has filled its own chunks' entries). An entry's tensors may be undefined.
void share_chunks(const dist::Communicator* ranks, std::vector<std::vector<torch::Tensor>>& per_chunk);

}  // namespace socnav::learn
