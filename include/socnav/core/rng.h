#pragma once
/// @file
/// Seeded random numbers. Everything random in socnav takes an `Rng` built from a seed,
/// and the draws are computed here (not by std::*_distribution, whose output differs
/// between standard libraries), so one seed gives one result everywhere.

#include <cstdint>

namespace socnav {

class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  /// Mixes a seed and a stream index into an independent seed (e.g. per episode or thread).
  static std::uint64_t derive(std::uint64_t seed, std::uint64_t stream);

  std::uint64_t next_u64();
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi); returns lo when hi <= lo.
  double uniform(double lo, double hi);
  /// Uniform integer in [0, n); n must be positive.
  std::uint64_t below(std::uint64_t n);
  /// Standard normal (Box-Muller).
  double normal();

 private:
  std::uint64_t state_[4];
};

}  // namespace socnav
