#pragma once
/// @file
/// Descriptive statistics of a sample: mean, sample standard deviation and a t-based 95%
/// confidence interval of the mean.

#include <optional>
#include <vector>

namespace socnav::eval {

struct Stats {
  int n = 0;
  /// Absent for an empty sample.
  std::optional<double> mean;
  /// Sample standard deviation (divisor n - 1); absent for n < 2.
  std::optional<double> std;
  /// Half-width of the 95% interval of the mean, t(0.975, n - 1) * std / sqrt(n);
  /// absent for n < 2, where no interval can be estimated.
  std::optional<double> ci95_half;
  double min = 0.0, max = 0.0;

  std::optional<double> ci95_low() const;
  std::optional<double> ci95_high() const;
};

/// Statistics of `values` (all finite; asserted).
Stats describe(const std::vector<double>& values);

/// How a paired difference (this minus the reference) reads: `More` when its whole 95%
/// interval lies above 0, `Less` below, `Tie` when the interval holds 0 or cannot be
/// estimated (fewer than two pairs).
enum class Verdict { More, Less, Tie };

Verdict verdict(const Stats& difference);

/// "more", "less", "tie".
const char* to_string(Verdict verdict);

/// The 0.975 quantile of Student's t distribution with `dof` >= 1 degrees of freedom
/// (12.706 for 1, 2.262 for 9, 1.960 in the limit), to about 1e-9.
double t_quantile_975(int dof);

/// The p-quantile (0 <= p <= 1) of sorted `values` with linear interpolation between
/// order statistics (Hyndman and Fan type 7, numpy's default). `values` must not be empty.
double quantile(const std::vector<double>& sorted_values, double p);

}  // namespace socnav::eval
