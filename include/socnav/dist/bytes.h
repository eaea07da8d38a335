#pragma once
/// @file
/// Packing plain values into the byte blocks ranks exchange. Both sides run the same
/// build on the same kind of machine (an MPI job's rule), so values travel as raw bytes.

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "socnav/core/error.h"
#include "socnav/dist/communicator.h"

namespace socnav::dist {

class ByteWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "only plain values travel as bytes");
    append(&value, sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>, "only plain values travel as bytes");
    put<std::uint64_t>(values.size());
    append(values.data(), values.size() * sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    append(s.data(), s.size());
  }
  void append(const void* data, std::size_t size) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes_.insert(bytes_.end(), p, p + size);
  }
  Bytes take() { return std::move(bytes_); }

 private:
  Bytes bytes_;
};

/// Reads what a ByteWriter wrote, in the same order; a short block throws socnav::Error.
class ByteReader {
 public:
  explicit ByteReader(const Bytes& bytes) : bytes_(bytes) {}

  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>, "only plain values travel as bytes");
    T value;
    copy(&value, sizeof(T));
    return value;
  }
  template <class T>
  std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    if (n > (bytes_.size() - at_) / sizeof(T)) fail();
    std::vector<T> values(n);
    copy(values.data(), n * sizeof(T));
    return values;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    if (n > bytes_.size() - at_) fail();
    std::string s(n, '\0');
    copy(s.data(), n);
    return s;
  }
  void copy(void* out, std::size_t size) {
    if (size > bytes_.size() - at_) fail();
    if (size > 0) std::memcpy(out, bytes_.data() + at_, size);
    at_ += size;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  [[noreturn]] static void fail() {
    throw Error("internal error: a block from another rank is shorter than its contents (mismatched builds?)");
  }
  const Bytes& bytes_;
  std::size_t at_ = 0;
};

}  // namespace socnav::dist
