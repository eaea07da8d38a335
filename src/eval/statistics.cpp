#include "socnav/eval/statistics.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace socnav::eval {
namespace {

// continued fraction of the regularized incomplete beta function (Numerical Recipes, betacf)
double beta_continued_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  d = 1.0 / (std::abs(d) < kTiny ? kTiny : d);
  double h = d;
  for (int m = 1; m <= 300; ++m) {
    const double m2 = 2.0 * m;
    for (const double num :
         {m * (b - m) * x / ((a + m2 - 1.0) * (a + m2)), -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0))}) {
      d = 1.0 + num * d;
      d = 1.0 / (std::abs(d) < kTiny ? kTiny : d);
      c = 1.0 + num / c;
      c = std::abs(c) < kTiny ? kTiny : c;
      h *= d * c;
    }
    if (std::abs(d * c - 1.0) < 1e-15) break;
  }
  return h;
}

double regularized_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_continued_fraction(a, b, x) / a;
  return 1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b;
}

// P(|T| > t) for Student's t with `dof` degrees of freedom
double two_sided_tail(double t, double dof) { return regularized_beta(0.5 * dof, 0.5, dof / (dof + t * t)); }

}  // namespace

std::optional<double> Stats::ci95_low() const {
  if (!mean || !ci95_half) return std::nullopt;
  return *mean - *ci95_half;
}

std::optional<double> Stats::ci95_high() const {
  if (!mean || !ci95_half) return std::nullopt;
  return *mean + *ci95_half;
}

double t_quantile_975(int dof) {
  assert(dof >= 1);
  // the tail falls with t: bisect for P(|T| > t) = 0.05
  double lo = 1.9, hi = 13.0;
  for (int i = 0; i < 100 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (two_sided_tail(mid, dof) > 0.05 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Stats describe(const std::vector<double>& values) {
  Stats s;
  s.n = int(values.size());
  if (values.empty()) return s;
  double sum = 0.0;
  s.min = s.max = values.front();
  for (const double v : values) {
    assert(std::isfinite(v));
    sum += v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  const double mean = sum / s.n;
  s.mean = mean;
  if (s.n < 2) return s;
  double squares = 0.0;
  for (const double v : values) squares += (v - mean) * (v - mean);
  const double sd = std::sqrt(squares / (s.n - 1));
  s.std = sd;
  s.ci95_half = t_quantile_975(s.n - 1) * sd / std::sqrt(double(s.n));
  return s;
}

double quantile(const std::vector<double>& sorted_values, double p) {
  assert(!sorted_values.empty() && p >= 0.0 && p <= 1.0);
  const double h = p * double(sorted_values.size() - 1);
  const std::size_t below = std::size_t(std::floor(h));
  if (below + 1 >= sorted_values.size()) return sorted_values.back();
  return sorted_values[below] + (h - double(below)) * (sorted_values[below + 1] - sorted_values[below]);
}

Verdict verdict(const Stats& difference) {
  const std::optional<double> low = difference.ci95_low(), high = difference.ci95_high();
  if (!low || !high) return Verdict::Tie;
  if (*low > 0.0) return Verdict::More;
  if (*high < 0.0) return Verdict::Less;
  return Verdict::Tie;
}

const char* to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::More:
      return "more";
    case Verdict::Less:
      return "less";
    case Verdict::Tie:
      break;
  }
  return "tie";
}

}  // namespace socnav::eval
