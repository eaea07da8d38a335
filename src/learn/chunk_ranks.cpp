#include "chunk_ranks.h"

#include "socnav/dist/bytes.h"
#include "socnav/dist/communicator.h"

namespace socnav::learn {
namespace {

void put(dist::ByteWriter& w, const torch::Tensor& t) {
  w.put<std::uint8_t>(t.defined());
  if (!t.defined()) return;
  const torch::Tensor c = t.detach().contiguous();
  w.put<std::int8_t>(static_cast<std::int8_t>(c.scalar_type()));
  w.put_vector(c.sizes().vec());
  w.append(c.data_ptr(), std::size_t(c.numel()) * c.element_size());
}

torch::Tensor get_tensor(dist::ByteReader& r) {
  if (r.get<std::uint8_t>() == 0) return {};
  const auto type = static_cast<torch::ScalarType>(r.get<std::int8_t>());
  const std::vector<std::int64_t> sizes = r.get_vector<std::int64_t>();
  torch::Tensor t = torch::empty(sizes, torch::TensorOptions().dtype(type));
  r.copy(t.data_ptr(), std::size_t(t.numel()) * t.element_size());
  return t;
}

}  // namespace

std::vector<int> owned_chunks(int chunks, const dist::Communicator* ranks) {
  const int size = ranks ? ranks->size() : 1, rank = ranks ? ranks->rank() : 0;
  std::vector<int> owned;
  for (int c = rank; c < chunks; c += size) owned.push_back(c);
  return owned;
}

void share_chunks(const dist::Communicator* ranks, std::vector<std::vector<torch::Tensor>>& per_chunk) {
  if (ranks == nullptr || ranks->size() == 1) return;
  const int chunks = int(per_chunk.size());
  dist::ByteWriter w;
  for (const int c : owned_chunks(chunks, ranks)) {
    w.put<std::uint64_t>(per_chunk[std::size_t(c)].size());
    for (const torch::Tensor& t : per_chunk[std::size_t(c)]) put(w, t);
  }
  const std::vector<dist::Bytes> blocks = ranks->all_gather(w.take());
  const int size = ranks->size();
  for (int q = 0; q < size; ++q) {
    if (q == ranks->rank()) continue;
    dist::ByteReader r(blocks[std::size_t(q)]);
    for (int c = q; c < chunks; c += size) {
      std::vector<torch::Tensor>& entry = per_chunk[std::size_t(c)];
      entry.resize(r.get<std::uint64_t>());
      for (torch::Tensor& t : entry) t = get_tensor(r);
    }
    if (!r.done()) throw Error("internal error: rank " + std::to_string(q) + " sent more chunks than it owns");
  }
}

}  // namespace socnav::learn
