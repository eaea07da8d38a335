#pragma once
/// @file
/// Trust region policy optimisation (Schulman et al. 2015) of a diagonal Gaussian policy
/// with a state-independent learned log standard deviation: the surrogate gradient,
/// conjugate gradient on Fisher-vector products with damping, a step scaled to the KL
/// bound, and a backtracking line search that accepts only a finite step within the KL
/// bound that improves the surrogate, else keeps the old policy.
///
/// Fisher-vector products use the Gauss-Newton form of the mean KL's Hessian at the old
/// policy, F v = J^T diag(1 / sigma^2) J v / N for the mean's parameters plus 2 v for the
/// log standard deviations (the two blocks do not couple there): J v comes from the
/// backward pass of a backward pass with respect to its (linear) output weights, J^T u
/// from an ordinary backward pass, both on graphs built once per update. It needs no
/// double backpropagation of the KL through the convolutions (bench/trpo_bench.cpp: 1.7
/// against 2.1 forward-backward passes per product), and it is exact at the old
/// parameters, which is where TRPO evaluates it. Products use every `fvp_every`-th
/// sample of the batch.
///
/// Work is split into chunks of `chunk_size` samples shared by `threads` workers
/// (chunked_gradient.h), summed in chunk order: the result does not depend on the thread count.

#include <torch/torch.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "socnav/learn/adversarial_config.h"

namespace socnav::dist {
class Communicator;
}

namespace socnav::learn {

/// How TRPO sees a diagonal Gaussian policy held in a module.
struct GaussianPolicy {
  /// A Cloneable module (workers use clones).
  std::shared_ptr<torch::nn::Module> module;
  /// Name of the log standard deviation parameter (A values).
  std::string log_std_name;
  /// Parameters TRPO leaves alone: names starting with one of these prefixes.
  std::vector<std::string> frozen_prefixes;
};

struct TrpoBatch {
  torch::Tensor actions;     ///< N x A, the actions taken
  torch::Tensor advantages;  ///< N
  /// The policy's mean actions (rows x A) at the batch rows `rows` (int64), computed by
  /// `replica` (a clone of the module, or the module itself) from the batch's observations,
  /// which the function holds; called only within `Trpo::step` (or `prepare` and what follows).
  std::function<torch::Tensor(torch::nn::Module& replica, const torch::Tensor& rows)> mean;
  /// Optional: a differentiable objective of the policy module itself, maximised with the
  /// surrogate under the same KL bound (GAIL's anchor to the expert's actions, DAPG's
  /// behavior-cloning term). It must give the same value on every rank.
  std::function<torch::Tensor(torch::nn::Module& policy)> extra_objective = nullptr;
};

struct TrpoStats {
  bool accepted = false;
  /// Mean KL(old || new) and the surrogate's gain of the kept parameters (0 when rejected);
  /// the gain includes the entropy term and the extra objective.
  double kl = 0.0, surrogate_gain = 0.0;
  /// The gain the linear model predicted for the full step.
  double expected_gain = 0.0;
  /// Entropy of the policy before the step, nats per decision.
  double entropy = 0.0;
  int backtracks = 0;
  double gradient_s = 0.0, fvp_s = 0.0, line_search_s = 0.0;
  int fvp_samples = 0, fvp_products = 0;
};

class Trpo {
 public:
  /// With `ranks`, every rank computes its share of each chunked sum (gradient,
  /// Fisher-vector products, line-search losses) and receives the others' (chunk_ranks.h):
  /// every rank must hold the same policy and batch, and keeps the same parameters.
  Trpo(GaussianPolicy policy, TrpoConfig config, int threads, const dist::Communicator* ranks = nullptr);
  ~Trpo();
  Trpo(const Trpo&) = delete;
  Trpo& operator=(const Trpo&) = delete;

  /// One update on a batch: prepare, surrogate gradient, natural step, line search.
  TrpoStats step(const TrpoBatch& batch);

  // The stages of `step`, for tests and diagnostics.
  /// Records the old policy's means and log-probabilities of the batch and builds the
  /// Fisher-vector product's graphs on its subsample.
  void prepare(const TrpoBatch& batch);
  /// The gradient of the surrogate (mean ratio x advantage, plus the entropy term and the
  /// extra objective) at the old parameters.
  torch::Tensor surrogate_gradient();
  /// F v (without damping) at the old parameters.
  torch::Tensor fisher_vector_product(const torch::Tensor& v);
  /// Conjugate-gradient solution of (F + damping) x = g scaled to the KL bound, and the
  /// gain it predicts.
  std::pair<torch::Tensor, double> natural_step(const torch::Tensor& gradient);
  /// Tries old + f * full_step for f = 1, backtrack, backtrack^2, ...; keeps the first
  /// finite one within the KL bound whose surrogate gain is positive, else restores the old.
  TrpoStats line_search(const torch::Tensor& full_step, double expected_gain);

  /// The parameters TRPO moves, flattened in `module->named_parameters()` order.
  torch::Tensor flat_parameters() const;
  void set_flat_parameters(const torch::Tensor& flat);
  /// Mean KL(old || current) and surrogate gain (with the entropy term and the extra
  /// objective) of the current parameters over the batch.
  std::pair<double, double> kl_and_gain();
  int fvp_samples() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Solves A x = b for a symmetric positive definite A given as a product, by
/// `iterations` steps of conjugate gradient (stopping early when r.r < tolerance).
torch::Tensor conjugate_gradient(const std::function<torch::Tensor(const torch::Tensor&)>& product,
                                 const torch::Tensor& b, int iterations, double tolerance);

/// Log density of `actions` (N x A) under N(mean, exp(log_std)^2) per row (N).
torch::Tensor gaussian_log_prob(const torch::Tensor& actions, const torch::Tensor& mean, const torch::Tensor& log_std);

}  // namespace socnav::learn
