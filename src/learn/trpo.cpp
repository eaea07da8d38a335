#include "socnav/learn/trpo.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "chunk_ranks.h"
#include "socnav/core/clock.h"
#include "socnav/core/error.h"
#include "socnav/learn/chunked_gradient.h"

namespace socnav::learn {
namespace {

using Clock = SteadyClock;

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

/// Mean KL(old || new) summed over the rows of a chunk, divided by `n`.
torch::Tensor kl_sum(const torch::Tensor& old_mean, const torch::Tensor& old_log_std, const torch::Tensor& mean,
                     const torch::Tensor& log_std, double n) {
  const torch::Tensor var = torch::exp(2 * log_std);
  const torch::Tensor per_dim =
      log_std - old_log_std + (torch::exp(2 * old_log_std) + (old_mean - mean).pow(2)) / (2 * var) - 0.5;
  return per_dim.sum() / n;
}

}  // namespace

TrpoConfig parse_trpo_config(const ConfigNode& n) {
  TrpoConfig c;
  c.max_kl = n.number("max_kl", 1e-6, 1.0, c.max_kl);
  c.damping = n.number("damping", 0.0, 100.0, c.damping);
  c.cg_iterations = int(n.integer("cg_iterations", 1, 1000, c.cg_iterations));
  c.cg_tolerance = n.number("cg_tolerance", 0.0, 1.0, c.cg_tolerance);
  c.line_search_steps = int(n.integer("line_search_steps", 1, 100, c.line_search_steps));
  c.backtrack_factor = n.number("backtrack_factor", 0.01, 0.99, c.backtrack_factor);
  c.fvp_every = int(n.integer("fvp_every", 1, 1000, c.fvp_every));
  c.chunk_size = int(n.integer("chunk_size", 1, 100000, c.chunk_size));
  c.entropy_coefficient = n.number("entropy_coefficient", 0.0, 10.0, c.entropy_coefficient);
  return c;
}

torch::Tensor gaussian_log_prob(const torch::Tensor& actions, const torch::Tensor& mean, const torch::Tensor& log_std) {
  const torch::Tensor z = (actions - mean) / torch::exp(log_std);
  return (-0.5 * z.pow(2) - log_std - 0.5 * std::log(2.0 * M_PI)).sum(1);
}

torch::Tensor conjugate_gradient(const std::function<torch::Tensor(const torch::Tensor&)>& product,
                                 const torch::Tensor& b, int iterations, double tolerance) {
  torch::Tensor x = torch::zeros_like(b);
  torch::Tensor r = b.clone(), p = b.clone();
  double rr = r.dot(r).item<double>();
  for (int i = 0; i < iterations && rr >= tolerance; ++i) {
    const torch::Tensor ap = product(p);
    const double pap = p.dot(ap).item<double>();
    if (!(pap > 0)) break;  // not positive definite along p (numerical trouble): keep what we have
    const double alpha = rr / pap;
    x.add_(p, alpha);
    r.add_(ap, -alpha);
    const double rr_new = r.dot(r).item<double>();
    p = r + (rr_new / rr) * p;
    rr = rr_new;
  }
  return x;
}

/// One chunk of the Fisher-vector product's subsample: a frozen copy of the old policy,
/// its means and J^T u as a function of u, kept for every product of an update.
struct FvpChunk {
  std::shared_ptr<torch::nn::Module> replica;
  torch::Tensor mean, u;
  /// The parameters the mean depends on (indices into the optimised list) and J^T u for each.
  std::vector<std::size_t> used;
  std::vector<torch::Tensor> used_params, jtu;
};

struct Trpo::Impl {
  GaussianPolicy policy;
  TrpoConfig config;
  const dist::Communicator* ranks;
  WorkerPool pool;
  std::vector<std::string> names;
  std::vector<std::int64_t> offsets, sizes;
  std::int64_t total = 0;
  std::size_t log_std_index = 0;
  std::vector<std::shared_ptr<torch::nn::Module>> replicas;

  // the update being prepared
  TrpoBatch batch;
  std::int64_t n = 0;
  double old_gain = 0.0, old_extra = 0.0;
  torch::Tensor old_mean, old_log_std, old_log_prob, old_flat;
  std::vector<FvpChunk> fvp_chunks;
  std::vector<int> fvp_owned;  ///< the chunks whose graphs this rank holds
  std::int64_t fvp_n = 0;
  int fvp_products = 0;

  Impl(GaussianPolicy p, TrpoConfig c, int threads, const dist::Communicator* r)
      : policy(std::move(p)), config(c), ranks(r), pool(threads) {
    bool has_log_std = false;
    for (const auto& item : policy.module->named_parameters()) {
      bool frozen = false;
      for (const std::string& prefix : policy.frozen_prefixes) frozen = frozen || starts_with(item.key(), prefix);
      if (frozen) continue;
      if (item.key() == policy.log_std_name) log_std_index = names.size(), has_log_std = true;
      names.push_back(item.key());
      offsets.push_back(total);
      sizes.push_back(item.value().numel());
      total += item.value().numel();
    }
    if (!has_log_std) throw Error("TRPO: the policy has no parameter '" + policy.log_std_name + "'");
    for (int w = 0; w < threads; ++w) replicas.push_back(policy.module->clone());
  }

  std::vector<torch::Tensor> optimised(torch::nn::Module& m) const {
    const auto all = m.named_parameters();
    std::vector<torch::Tensor> out;
    for (const std::string& name : names) out.push_back(all[name]);
    return out;
  }

  void sync_replicas() {
    torch::NoGradGuard no_grad;
    const auto params = policy.module->parameters();
    for (const auto& replica : replicas) {
      const auto rp = replica->parameters();
      for (std::size_t i = 0; i < params.size(); ++i) rp[i].copy_(params[i]);
    }
  }

  int chunks_of(std::int64_t count) const { return int((count + config.chunk_size - 1) / config.chunk_size); }

  /// Runs `task(replica, rows)` in parallel over this rank's chunks of [0, count),
  /// each filling its entry of the result, then gives every rank every chunk's entry.
  using ChunkTask = std::function<std::vector<torch::Tensor>(torch::nn::Module&, const torch::Tensor&)>;
  std::vector<std::vector<torch::Tensor>> for_chunks(std::int64_t count, const ChunkTask& task) {
    const std::int64_t size = config.chunk_size;
    std::vector<std::vector<torch::Tensor>> results(static_cast<std::size_t>(chunks_of(count)));
    const std::vector<int> owned = owned_chunks(int(results.size()), ranks);
    pool.run(int(owned.size()), [&](int worker, int k) {
      const int c = owned[std::size_t(k)];
      const std::int64_t first = std::int64_t(c) * size;
      const torch::Tensor rows = torch::arange(first, std::min(count, first + size), torch::kLong);
      results[std::size_t(c)] = task(*replicas[std::size_t(worker)], rows);
    });
    share_chunks(ranks, results);
    return results;
  }

  torch::Tensor flatten(const std::vector<torch::Tensor>& pieces, const std::vector<std::size_t>& index) const {
    torch::Tensor flat = torch::zeros({total});
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      if (!pieces[k].defined()) continue;
      const std::size_t i = index.empty() ? k : index[k];
      flat.narrow(0, offsets[i], sizes[i]).copy_(pieces[k].reshape({-1}));
    }
    return flat;
  }

  torch::Tensor log_std_of(torch::nn::Module& m) const { return m.named_parameters()[policy.log_std_name]; }

  /// The parts of the objective that do not ratio the batch: beta * entropy (the log
  /// standard deviations' sum, up to a constant) and the extra objective, of the policy itself.
  torch::Tensor unbatched_objective() {
    torch::Tensor o = config.entropy_coefficient * log_std_of(*policy.module).sum();
    if (batch.extra_objective) o = o + batch.extra_objective(*policy.module);
    return o;
  }

  void build_fvp_graphs() {
    fvp_chunks.clear();
    const torch::Tensor sub = torch::arange(0, n, config.fvp_every, torch::kLong);
    fvp_n = sub.size(0);
    const std::int64_t size = config.chunk_size;
    const int chunks = int((fvp_n + size - 1) / size);
    fvp_chunks.resize(static_cast<std::size_t>(chunks));
    // a clone per chunk on every rank: cloning draws from LibTorch's generator
    for (FvpChunk& chunk : fvp_chunks) chunk.replica = policy.module->clone();
    fvp_owned = owned_chunks(chunks, ranks);
    pool.run(int(fvp_owned.size()), [&](int, int k) {
      const int c = fvp_owned[std::size_t(k)];
      const torch::AutoGradMode grad(true);
      FvpChunk& chunk = fvp_chunks[std::size_t(c)];
      const std::int64_t first = std::int64_t(c) * size;
      const torch::Tensor rows = sub.narrow(0, first, std::min(size, fvp_n - first));
      chunk.mean = batch.mean(*chunk.replica, rows);
      chunk.u = torch::zeros_like(chunk.mean, torch::requires_grad());
      const std::vector<torch::Tensor> params = optimised(*chunk.replica);
      const auto jtu = torch::autograd::grad({chunk.mean}, params, {chunk.u}, true, true, true);
      for (std::size_t i = 0; i < params.size(); ++i) {
        if (!jtu[i].defined()) continue;
        chunk.used.push_back(i);
        chunk.used_params.push_back(params[i]);
        chunk.jtu.push_back(jtu[i]);
      }
    });
  }
};

Trpo::Trpo(GaussianPolicy policy, TrpoConfig config, int threads, const dist::Communicator* ranks)
    : impl_(std::make_unique<Impl>(std::move(policy), config, threads, ranks)) {}
Trpo::~Trpo() = default;

int Trpo::fvp_samples() const { return int(impl_->fvp_n); }

torch::Tensor Trpo::flat_parameters() const {
  torch::NoGradGuard no_grad;
  return impl_->flatten(impl_->optimised(*impl_->policy.module), {});
}

void Trpo::set_flat_parameters(const torch::Tensor& flat) {
  torch::NoGradGuard no_grad;
  const std::vector<torch::Tensor> params = impl_->optimised(*impl_->policy.module);
  for (std::size_t i = 0; i < params.size(); ++i) {
    params[i].copy_(flat.narrow(0, impl_->offsets[i], impl_->sizes[i]).view_as(params[i]));
  }
}

void Trpo::prepare(const TrpoBatch& batch) {
  Impl& m = *impl_;
  m.batch = batch;
  m.n = batch.actions.size(0);
  if (m.n < 1 || batch.advantages.size(0) != m.n) throw Error("TRPO: a batch needs as many advantages as actions");
  if (!batch.mean) throw Error("TRPO: a batch needs the policy's mean function of its observations");
  m.sync_replicas();
  std::vector<torch::Tensor> means;
  for (auto& chunk : m.for_chunks(m.n, [&](torch::nn::Module&replica, const torch::Tensor&rows) {
         torch::NoGradGuard no_grad;
         return std::vector<torch::Tensor>{m.batch.mean(replica, rows)};
       })) {
    means.push_back(chunk.at(0));
  }
  torch::NoGradGuard no_grad;
  m.old_mean = torch::cat(means, 0);
  m.old_log_std = m.log_std_of(*m.policy.module).detach().clone();
  m.old_log_prob = gaussian_log_prob(batch.actions, m.old_mean, m.old_log_std);
  m.old_gain = batch.advantages.to(torch::kDouble).mean().item<double>();
  m.old_extra = m.unbatched_objective().item<double>();
  m.old_flat = flat_parameters();
  m.build_fvp_graphs();
  m.fvp_products = 0;
}

torch::Tensor Trpo::surrogate_gradient() {
  Impl& m = *impl_;
  m.sync_replicas();
  const auto flat = m.for_chunks(m.n, [&](torch::nn::Module& replica, const torch::Tensor& rows) {
    const torch::AutoGradMode grad(true);
    const torch::Tensor mean = m.batch.mean(replica, rows);
    const torch::Tensor log_prob =
        gaussian_log_prob(m.batch.actions.index_select(0, rows), mean, m.log_std_of(replica));
    const torch::Tensor ratio = torch::exp(log_prob - m.old_log_prob.index_select(0, rows));
    const torch::Tensor gain = (ratio * m.batch.advantages.index_select(0, rows)).sum() / double(m.n);
    return std::vector<torch::Tensor>{
        m.flatten(torch::autograd::grad({gain}, m.optimised(replica), {}, false, false, true), {})};
  });
  torch::Tensor g = flat[0].at(0);
  for (std::size_t c = 1; c < flat.size(); ++c) g = g + flat[c].at(0);
  const torch::AutoGradMode grad(true);
  return g + m.flatten(torch::autograd::grad({m.unbatched_objective()}, m.optimised(*m.policy.module), {}, false, false,
                                             true),
                       {});
}

torch::Tensor Trpo::fisher_vector_product(const torch::Tensor& v) {
  Impl& m = *impl_;
  ++m.fvp_products;
  const torch::Tensor inv_var = torch::exp(-2 * m.old_log_std);
  std::vector<std::vector<torch::Tensor>> flat(m.fvp_chunks.size());
  m.pool.run(int(m.fvp_owned.size()), [&](int, int k) {
    const int c = m.fvp_owned[std::size_t(k)];
    const torch::AutoGradMode grad(true);
    FvpChunk& chunk = m.fvp_chunks[std::size_t(c)];
    std::vector<torch::Tensor> pieces;
    for (std::size_t k = 0; k < chunk.used.size(); ++k) {
      const std::size_t i = chunk.used[k];
      pieces.push_back(v.narrow(0, m.offsets[i], m.sizes[i]).view_as(chunk.jtu[k]));
    }
    // J v: J^T u is linear in u, so its derivative along v is J v
    const torch::Tensor jv = torch::autograd::grad(chunk.jtu, {chunk.u}, pieces, true, false, true)[0];
    const torch::Tensor w = jv.defined() ? jv * inv_var / double(m.fvp_n) : torch::zeros_like(chunk.mean);
    flat[std::size_t(c)] = {
        m.flatten(torch::autograd::grad({chunk.mean}, chunk.used_params, {w}, true, false, true), chunk.used)};
  });
  share_chunks(m.ranks, flat);
  torch::Tensor fv = torch::zeros({m.total});
  for (const auto& f : flat) fv += f.at(0);
  // the log standard deviations' block of the mean KL's Hessian: 2 per dimension
  const std::int64_t o = m.offsets[m.log_std_index], s = m.sizes[m.log_std_index];
  fv.narrow(0, o, s).add_(v.narrow(0, o, s), 2.0);
  return fv;
}

std::pair<torch::Tensor, double> Trpo::natural_step(const torch::Tensor& gradient) {
  const double damping = impl_->config.damping;
  auto damped = [&](const torch::Tensor& v) { return fisher_vector_product(v) + damping * v; };
  const torch::Tensor x = conjugate_gradient(damped, gradient, impl_->config.cg_iterations, impl_->config.cg_tolerance);
  const double shs = 0.5 * x.dot(damped(x)).item<double>();
  if (!(shs > 0) || !std::isfinite(shs)) return {torch::zeros_like(gradient), 0.0};
  const torch::Tensor step = x * std::sqrt(impl_->config.max_kl / shs);
  return {step, gradient.dot(step).item<double>()};
}

std::pair<double, double> Trpo::kl_and_gain() {
  Impl& m = *impl_;
  m.sync_replicas();
  const auto parts = m.for_chunks(m.n, [&](torch::nn::Module& replica, const torch::Tensor& rows) {
    torch::NoGradGuard no_grad;
    const torch::Tensor mean = m.batch.mean(replica, rows);
    const torch::Tensor log_std = m.log_std_of(replica);
    const torch::Tensor log_prob = gaussian_log_prob(m.batch.actions.index_select(0, rows), mean, log_std);
    const torch::Tensor ratio = torch::exp(log_prob - m.old_log_prob.index_select(0, rows));
    const double gain = (ratio * m.batch.advantages.index_select(0, rows)).sum().item<double>() / double(m.n);
    const double kl =
        kl_sum(m.old_mean.index_select(0, rows), m.old_log_std, mean, log_std, double(m.n)).item<double>();
    return std::vector<torch::Tensor>{torch::tensor({kl, gain}, torch::kDouble)};
  });
  double kl = 0, gain = 0;
  for (const auto& part : parts) {
    const double* v = part.at(0).data_ptr<double>();
    kl += v[0], gain += v[1];
  }
  torch::NoGradGuard no_grad;
  return {kl, gain - m.old_gain + m.unbatched_objective().item<double>() - m.old_extra};
}

TrpoStats Trpo::line_search(const torch::Tensor& full_step, double expected_gain) {
  Impl& m = *impl_;
  TrpoStats s;
  s.expected_gain = expected_gain;
  double fraction = 1.0;
  for (int k = 0; k < m.config.line_search_steps; ++k, fraction *= m.config.backtrack_factor) {
    set_flat_parameters(m.old_flat + fraction * full_step);
    const auto [kl, gain] = kl_and_gain();
    if (std::isfinite(kl) && std::isfinite(gain) && kl <= m.config.max_kl && gain > 0) {
      s.accepted = true;
      s.kl = kl;
      s.surrogate_gain = gain;
      s.backtracks = k;
      return s;
    }
  }
  set_flat_parameters(m.old_flat);
  s.backtracks = m.config.line_search_steps;
  return s;
}

TrpoStats Trpo::step(const TrpoBatch& batch) {
  auto t0 = Clock::now();
  prepare(batch);
  const torch::Tensor g = surrogate_gradient();
  const double gradient_s = seconds_since(t0);
  t0 = Clock::now();
  const auto [full_step, expected] = natural_step(g);
  const double fvp_s = seconds_since(t0);
  t0 = Clock::now();
  TrpoStats s = line_search(full_step, expected);
  s.line_search_s = seconds_since(t0);
  s.gradient_s = gradient_s;
  s.fvp_s = fvp_s;
  s.fvp_samples = fvp_samples();
  s.fvp_products = impl_->fvp_products;
  s.entropy = (impl_->old_log_std + 0.5 * std::log(2.0 * M_PI * M_E)).sum().item<double>();
  // the batch's functions hold the caller's observations, which do not outlive this step
  impl_->batch = TrpoBatch{};
  impl_->fvp_chunks.clear();
  return s;
}

}  // namespace socnav::learn
