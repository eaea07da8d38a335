// TRPO: the Fisher-vector product against a finite-difference Hessian of the mean KL,
// the line search's acceptance rule, and a small control task learnt from scratch.

#include "socnav/learn/trpo.h"

#include <gtest/gtest.h>

#include <cmath>

#include "socnav/core/rng.h"
#include "socnav/learn/generator.h"

namespace socnav::learn {
namespace {

/// A small Gaussian policy: mean = fc2(tanh(fc1(obs))), an unused auxiliary head, log std.
struct TinyPolicyImpl : torch::nn::Cloneable<TinyPolicyImpl> {
  explicit TinyPolicyImpl(int inputs = 3, int hidden = 8) : inputs_(inputs), hidden_(hidden) { reset(); }
  void reset() override {
    fc1 = register_module("fc1", torch::nn::Linear(inputs_, hidden_));
    fc2 = register_module("fc2", torch::nn::Linear(hidden_, 2));
    aux = register_module("aux", torch::nn::Linear(hidden_, 2));
    log_std = register_parameter("log_std", torch::full({2}, -0.5));
  }
  torch::Tensor mean(const torch::Tensor& obs) { return fc2(torch::tanh(fc1(obs))); }
  int inputs_, hidden_;
  torch::nn::Linear fc1{nullptr}, fc2{nullptr}, aux{nullptr};
  torch::Tensor log_std;
};
TORCH_MODULE(TinyPolicy);

GaussianPolicy view_of(TinyPolicy& p) { return {p.ptr(), "log_std", {"aux."}}; }

/// A batch of `obs`: the policy's means at its rows.
TrpoBatch batch_of(const torch::Tensor& obs, const torch::Tensor& actions, const torch::Tensor& advantages) {
  return {actions, advantages, [obs](torch::nn::Module& m, const torch::Tensor& rows) {
            return dynamic_cast<TinyPolicyImpl&>(m).mean(obs.index_select(0, rows));
          }};
}

/// The mean KL(old || theta) of a double-precision copy, and its gradient by autograd.
struct ReferenceKl {
  TinyPolicy model;
  torch::Tensor obs, old_mean, old_log_std;
  std::vector<torch::Tensor> params;

  ReferenceKl(TinyPolicy& p, const torch::Tensor& o)
      : model(std::dynamic_pointer_cast<TinyPolicyImpl>(p->clone())), obs(o.to(torch::kDouble)) {
    model->to(torch::kDouble);
    torch::NoGradGuard no_grad;
    old_mean = model->mean(obs).clone();
    old_log_std = model->log_std.clone();
    for (const auto& item : model->named_parameters()) {
      if (item.key().rfind("aux.", 0) != 0) params.push_back(item.value());
    }
  }
  torch::Tensor flat() const {
    std::vector<torch::Tensor> f;
    for (const auto& p : params) f.push_back(p.detach().reshape({-1}));
    return torch::cat(f);
  }
  void set(const torch::Tensor& theta) {
    torch::NoGradGuard no_grad;
    std::int64_t o = 0;
    for (auto& p : params) {
      p.copy_(theta.narrow(0, o, p.numel()).view_as(p));
      o += p.numel();
    }
  }
  torch::Tensor kl_gradient(const torch::Tensor& theta) {
    set(theta);
    const torch::Tensor m = model->mean(obs), ls = model->log_std;
    // closed form of KL between diagonal Gaussians, written out independently of trpo.cpp
    const torch::Tensor kl =
        (ls - old_log_std + (old_log_std.exp().pow(2) + (old_mean - m).pow(2)) / (2 * ls.exp().pow(2)) - 0.5)
            .sum(1)
            .mean();
    std::vector<torch::Tensor> g = torch::autograd::grad({kl}, params);
    for (auto& x : g) x = x.reshape({-1});
    return torch::cat(g);
  }
};

TEST(Trpo, FisherVectorProductEqualsFiniteDifferenceHessianOfTheMeanKl) {
  torch::manual_seed(3);
  TinyPolicy policy;
  const torch::Tensor obs = torch::randn({40, 3});
  TrpoConfig config;
  config.fvp_every = 1;
  config.chunk_size = 16;  // three chunks, the last one short
  Trpo trpo(view_of(policy), config, 2);
  trpo.prepare(batch_of(obs, torch::randn({40, 2}), torch::randn({40})));
  // fc1 (3 x 8 + 8) + fc2 (8 x 2 + 2) + log_std (2); the auxiliary head is frozen
  ASSERT_EQ(trpo.flat_parameters().numel(), 52);

  ReferenceKl ref(policy, obs);
  const torch::Tensor theta0 = ref.flat();
  for (int trial = 0; trial < 3; ++trial) {
    const torch::Tensor v = torch::randn({52});
    const torch::Tensor fv = trpo.fisher_vector_product(v).to(torch::kDouble);
    const double eps = 1e-5;
    const torch::Tensor vd = v.to(torch::kDouble);
    const torch::Tensor hv = (ref.kl_gradient(theta0 + eps * vd) - ref.kl_gradient(theta0 - eps * vd)) / (2 * eps);
    const double rel = (fv - hv).norm().item<double>() / hv.norm().item<double>();
    EXPECT_LT(rel, 1e-4) << "trial " << trial;
  }
}

TEST(Trpo, TheProductIsTheSameForAnyThreadCount) {
  torch::manual_seed(4);
  TinyPolicy a;
  TinyPolicy b(std::dynamic_pointer_cast<TinyPolicyImpl>(a->clone()));
  const torch::Tensor obs = torch::randn({60, 3}), actions = torch::randn({60, 2}), adv = torch::randn({60});
  TrpoConfig config;
  config.chunk_size = 7;
  config.fvp_every = 2;
  Trpo one(view_of(a), config, 1), two(view_of(b), config, 2);
  one.prepare(batch_of(obs, actions, adv));
  two.prepare(batch_of(obs, actions, adv));
  const torch::Tensor v = torch::randn({52});
  EXPECT_TRUE(torch::equal(one.fisher_vector_product(v), two.fisher_vector_product(v)));
  EXPECT_TRUE(torch::equal(one.surrogate_gradient(), two.surrogate_gradient()));
}

TEST(Trpo, ConjugateGradientSolvesASymmetricPositiveDefiniteSystem) {
  torch::manual_seed(5);
  const torch::Tensor q = torch::randn({6, 6}, torch::kDouble);
  const torch::Tensor a = q.matmul(q.t()) + 0.5 * torch::eye(6, torch::kDouble);
  const torch::Tensor b = torch::randn({6}, torch::kDouble);
  const torch::Tensor x = conjugate_gradient([&](const torch::Tensor& v) { return a.matmul(v); }, b, 6, 1e-30);
  EXPECT_LT((a.matmul(x) - b).norm().item<double>(), 1e-8);
}

TEST(Trpo, AnAcceptedStepKeepsTheKlBoundAndImprovesTheSurrogate) {
  torch::manual_seed(6);
  TinyPolicy policy;
  const torch::Tensor obs = torch::randn({200, 3});
  torch::Tensor old_mean;
  {
    torch::NoGradGuard no_grad;
    old_mean = policy->mean(obs).clone();
  }
  const torch::Tensor old_log_std = policy->log_std.detach().clone();
  // actions with positive advantage lie to one side of the mean: a clear direction to move
  const torch::Tensor actions = old_mean + 0.3 * torch::randn({200, 2});
  const torch::Tensor adv = (actions - old_mean).select(1, 0).sign();
  TrpoConfig config;
  Trpo trpo(view_of(policy), config, 2);
  const TrpoStats s = trpo.step(batch_of(obs, actions, adv));
  ASSERT_TRUE(s.accepted);
  EXPECT_GT(s.surrogate_gain, 0.0);
  EXPECT_LE(s.kl, config.max_kl);
  // the KL of the kept parameters, recomputed from the networks' outputs
  torch::NoGradGuard no_grad;
  const torch::Tensor m = policy->mean(obs), ls = policy->log_std;
  const double kl =
      (ls - old_log_std + (old_log_std.exp().pow(2) + (old_mean - m).pow(2)) / (2 * ls.exp().pow(2)) - 0.5)
          .sum(1)
          .mean()
          .item<double>();
  EXPECT_NEAR(kl, s.kl, 1e-6);
  EXPECT_LE(kl, config.max_kl);
  EXPECT_GT(kl, 0.1 * config.max_kl);  // and it did move: the step is scaled to the bound
}

TEST(Trpo, AStepThatWorsensTheSurrogateIsRejectedAndTheOldParametersKept) {
  torch::manual_seed(7);
  TinyPolicy policy;
  const torch::Tensor obs = torch::randn({100, 3});
  Trpo trpo(view_of(policy), TrpoConfig{}, 2);
  trpo.prepare(batch_of(obs, torch::randn({100, 2}), torch::randn({100})));
  const torch::Tensor before = trpo.flat_parameters().clone();
  const auto [step, expected] = trpo.natural_step(trpo.surrogate_gradient());
  ASSERT_GT(expected, 0.0);
  const TrpoStats s = trpo.line_search(-step, expected);  // uphill reversed: every fraction worsens
  EXPECT_FALSE(s.accepted);
  EXPECT_EQ(s.surrogate_gain, 0.0);
  EXPECT_TRUE(torch::equal(trpo.flat_parameters(), before));
}

TEST(Trpo, TheEntropyTermWidensThePolicyWhenTheAdvantagesSayNothing) {
  // zero advantages: the objective is beta * (sum of log std), whose gradient is beta per
  // dimension; TRPO moves only the log standard deviations, and the gain it reports is
  // beta times their change
  torch::manual_seed(11);
  TinyPolicy policy;
  const torch::Tensor obs = torch::randn({100, 3});
  TrpoConfig config;
  config.entropy_coefficient = 0.1;
  Trpo trpo(view_of(policy), config, 2);
  const torch::Tensor before = policy->log_std.detach().clone();
  torch::Tensor mean_before;
  {
    torch::NoGradGuard no_grad;
    mean_before = policy->mean(obs).clone();
  }
  const TrpoStats s = trpo.step(batch_of(obs, torch::randn({100, 2}), torch::zeros({100})));
  ASSERT_TRUE(s.accepted);
  const torch::Tensor grown = policy->log_std.detach() - before;
  EXPECT_GT(grown.min().item<double>(), 0.0);
  EXPECT_NEAR(s.surrogate_gain, 0.1 * grown.sum().item<double>(), 1e-6);
  torch::NoGradGuard no_grad;
  EXPECT_LT((policy->mean(obs) - mean_before).abs().max().item<double>(), 1e-6);
}

TEST(Trpo, AnExtraObjectivePullsTheMeanTowardItsTarget) {
  // zero advantages and an objective of minus the squared distance of the mean to a
  // target (GAIL's anchor to the expert's actions): the step brings the mean closer
  torch::manual_seed(12);
  TinyPolicy policy;
  const torch::Tensor obs = torch::randn({100, 3});
  const torch::Tensor target = torch::tensor({0.8f, -0.3f}).repeat({100, 1});
  auto distance = [&] {
    torch::NoGradGuard no_grad;
    return (policy->mean(obs) - target).pow(2).sum(1).mean().item<double>();
  };
  const double before = distance();
  TrpoBatch batch = batch_of(obs, torch::randn({100, 2}), torch::zeros({100}));
  batch.extra_objective = [&](torch::nn::Module& m) {
    return -(dynamic_cast<TinyPolicyImpl&>(m).mean(obs) - target).pow(2).sum(1).mean();
  };
  Trpo trpo(view_of(policy), TrpoConfig{}, 2);
  const TrpoStats s = trpo.step(batch);
  ASSERT_TRUE(s.accepted);
  EXPECT_LT(distance(), before);
  EXPECT_NEAR(s.surrogate_gain, before - distance(), 1e-6);
  EXPECT_LE(s.kl, TrpoConfig{}.max_kl);
}

// A point mass reaching a goal: x' = x + dt * clamp(a, -1, 1), reward -|goal - x| per step.
struct PointMass {
  static constexpr int kHorizon = 25;
  static constexpr double kDt = 0.2;

  /// Return of one episode from `start` with a controller (obs = goal - position).
  template <typename Controller>
  static double episode(std::array<double, 2> x, Controller&& act, std::vector<std::array<float, 2>>* obs = nullptr,
                        std::vector<std::array<float, 2>>* actions = nullptr, std::vector<double>* rewards = nullptr) {
    double total = 0;
    for (int t = 0; t < kHorizon; ++t) {
      const std::array<float, 2> o{float(-x[0]), float(-x[1])};
      const std::array<float, 2> a = act(o);
      for (int i = 0; i < 2; ++i) x[i] += kDt * std::clamp(double(a[i]), -1.0, 1.0);
      const double r = -std::hypot(x[0], x[1]);
      total += r;
      if (obs) obs->push_back(o), actions->push_back(a), rewards->push_back(r);
    }
    return total;
  }
};

TEST(Trpo, LearnsAPointMassToReachItsGoal) {
  torch::manual_seed(8);
  TinyPolicy policy(2, 32);
  Rng starts_rng(9);
  std::vector<std::array<double, 2>> eval_starts;
  for (int k = 0; k < 32; ++k) eval_starts.push_back({starts_rng.uniform(-1, 1), starts_rng.uniform(-1, 1)});
  auto mean_return = [&](auto&& act) {
    double sum = 0;
    for (const auto& s : eval_starts) sum += PointMass::episode(s, act);
    return sum / double(eval_starts.size());
  };
  auto deterministic = [&](const std::array<float, 2>& o) {
    torch::NoGradGuard no_grad;
    const torch::Tensor m = policy->mean(torch::tensor({o[0], o[1]}).reshape({1, 2}));
    return std::array<float, 2>{m[0][0].item<float>(), m[0][1].item<float>()};
  };
  // the best a controller can do here: full speed toward the goal, then hold it
  const double oracle = mean_return([](const std::array<float, 2>& o) {
    return std::array<float, 2>{std::clamp(o[0] / float(PointMass::kDt), -1.f, 1.f),
                                std::clamp(o[1] / float(PointMass::kDt), -1.f, 1.f)};
  });
  const double initial = mean_return(deterministic);

  TrpoConfig config;
  config.max_kl = 0.02;
  config.fvp_every = 2;
  Trpo trpo(view_of(policy), config, 2);
  Rng rng(10);
  for (int iteration = 0; iteration < 60; ++iteration) {
    std::vector<std::array<float, 2>> obs, actions;
    std::vector<double> rewards;
    const int episodes = 16;
    for (int e = 0; e < episodes; ++e) {
      PointMass::episode(
          {rng.uniform(-1, 1), rng.uniform(-1, 1)},
          [&](const std::array<float, 2>& o) {
            const std::array<float, 2> m = deterministic(o);
            const float sd = std::exp(policy->log_std[0].item<float>());
            const float sd1 = std::exp(policy->log_std[1].item<float>());
            return std::array<float, 2>{m[0] + sd * float(rng.normal()), m[1] + sd1 * float(rng.normal())};
          },
          &obs, &actions, &rewards);
    }
    // returns to go, less their mean at each time step (a time-indexed baseline)
    std::vector<double> to_go(rewards.size()), baseline(PointMass::kHorizon, 0.0);
    for (int e = 0; e < episodes; ++e) {
      double g = 0;
      for (int t = PointMass::kHorizon - 1; t >= 0; --t) {
        const std::size_t i = std::size_t(e * PointMass::kHorizon + t);
        g = rewards[i] + 0.99 * g;
        to_go[i] = g;
        baseline[std::size_t(t)] += g / episodes;
      }
    }
    std::vector<float> adv(to_go.size());
    for (std::size_t i = 0; i < to_go.size(); ++i) adv[i] = float(to_go[i] - baseline[i % PointMass::kHorizon]);
    torch::Tensor a = torch::tensor(adv);
    a = (a - a.mean()) / (a.std() + 1e-8);
    const torch::Tensor obs_t = torch::from_blob(obs.data(), {std::int64_t(obs.size()), 2}, torch::kFloat32).clone();
    const torch::Tensor act_t =
        torch::from_blob(actions.data(), {std::int64_t(actions.size()), 2}, torch::kFloat32).clone();
    trpo.step(batch_of(obs_t, act_t, a));
  }
  const double learnt = mean_return(deterministic);
  // closes at least 80% of the gap between the untrained policy and the oracle
  EXPECT_GT(learnt - initial, 0.8 * (oracle - initial))
      << "initial " << initial << ", learnt " << learnt << ", oracle " << oracle;
}

}  // namespace
}  // namespace socnav::learn

namespace socnav::learn {
namespace {

TEST(Trpo, AGeneratorStepIsTheSameForAnyThreadCount) {
  torch::manual_seed(11);
  GeneratorConfig g;
  g.width_px = 16;
  g.height_px = 10;
  Generator a(g);
  Generator b(std::dynamic_pointer_cast<GeneratorImpl>(a->clone()));
  const std::int64_t n = 230;
  const torch::Tensor depth = 3.5 * torch::rand({n, 1, 10, 16}), desired = torch::randn({n, 2});
  const torch::Tensor actions = torch::randn({n, 2}), adv = torch::randn({n});
  auto view = [&](Generator& m) { return GaussianPolicy{m.ptr(), "log_std", {"force_hidden.", "force_out."}}; };
  const TrpoBatch batch{actions, adv, [&](torch::nn::Module& r, const torch::Tensor& rows) {
                          return dynamic_cast<GeneratorImpl&>(r)
                              .forward(depth.index_select(0, rows), desired.index_select(0, rows))
                              .action_mean;
                        }};
  Trpo one(view(a), TrpoConfig{}, 1), two(view(b), TrpoConfig{}, 2);
  one.prepare(batch);
  two.prepare(batch);
  const torch::Tensor ga = one.surrogate_gradient(), gb = two.surrogate_gradient();
  EXPECT_TRUE(torch::equal(ga, gb));
  const torch::Tensor v = torch::randn({ga.numel()});
  EXPECT_TRUE(torch::equal(one.fisher_vector_product(v), two.fisher_vector_product(v)));
  const auto [sa, ea] = one.natural_step(ga);
  const auto [sb, eb] = two.natural_step(gb);
  EXPECT_TRUE(torch::equal(sa, sb));
  EXPECT_EQ(one.kl_and_gain(), two.kl_and_gain());
  const TrpoStats x = one.line_search(sa, ea), y = two.line_search(sb, eb);
  EXPECT_EQ(x.kl, y.kl);
  EXPECT_TRUE(torch::equal(one.flat_parameters(), two.flat_parameters()));
}

}  // namespace
}  // namespace socnav::learn
