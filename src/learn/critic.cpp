#include "socnav/learn/critic.h"

#include <limits>

#include "batch_stream.h"
#include "socnav/core/error.h"

namespace socnav::learn {
namespace {

ImageInput parse_image_input(const ConfigNode& n, ImageInput fallback) {
  return n.choice("input", {"depth", "bc_features"}, fallback == ImageInput::Depth ? "depth" : "bc_features") == "depth"
             ? ImageInput::Depth
             : ImageInput::BcFeatures;
}

}  // namespace

CriticConfig parse_critic_config(const ConfigNode& n, CriticConfig c) {
  c.network = parse_score_network_config(n, c.network);
  c.input = parse_image_input(n, c.input);
  c.lipschitz = n.choice("lipschitz", {"clip", "gradient_penalty"},
                         c.lipschitz == Lipschitz::Clip ? "clip" : "gradient_penalty") == "clip"
                    ? Lipschitz::Clip
                    : Lipschitz::GradientPenalty;
  c.clip = n.number("clip", 1e-6, 10.0, c.clip);
  c.gradient_penalty = n.number("gradient_penalty", 0.0, 1e6, c.gradient_penalty);
  c.adam = n.choice("optimizer", {"rmsprop", "adam"}, c.adam ? "adam" : "rmsprop") == "adam";
  c.learning_rate = n.number("learning_rate", 1e-8, 1.0, c.learning_rate);
  c.rmsprop_alpha = n.number("rmsprop_alpha", 0.0, 0.9999, c.rmsprop_alpha);
  c.adam_beta1 = n.number("adam_beta1", 0.0, 0.9999, c.adam_beta1);
  c.adam_beta2 = n.number("adam_beta2", 0.0, 0.9999, c.adam_beta2);
  c.batch_size = int(n.integer("batch_size", 1, 100000, c.batch_size));
  c.steps = int(n.integer("steps", 0, 10000, c.steps));
  c.warmup_iterations = int(n.integer("warmup_iterations", 0, 100000, c.warmup_iterations));
  c.warmup_steps = int(n.integer("warmup_steps", 0, 10000, c.warmup_steps));
  c.chunk_size = int(n.integer("chunk_size", 1, 100000, c.chunk_size));
  return c;
}

ValueConfig parse_value_config(const ConfigNode& n, ValueConfig c) {
  c.network = parse_score_network_config(n, c.network);
  c.input = parse_image_input(n, c.input);
  c.learning_rate = n.number("learning_rate", 1e-8, 1.0, c.learning_rate);
  c.epochs = int(n.integer("epochs", 0, 1000, c.epochs));
  c.batch_size = int(n.integer("batch_size", 1, 100000, c.batch_size));
  c.chunk_size = int(n.integer("chunk_size", 1, 100000, c.chunk_size));
  return c;
}

PairTensors PairTensors::rows(const torch::Tensor& index) const {
  return {image.index_select(0, index), desired_force.index_select(0, index), action.index_select(0, index)};
}

ExpertPairs load_expert_pairs(const std::string& path, bool held_out) {
  const data::DatasetReader reader = open_complete_dataset(path);
  const data::Split split = held_out ? data::Split::Eval : data::Split::Train;
  const std::int64_t pairs = BatchStream(reader, split, 1, 1, 0).size();
  if (pairs == 0) throw Error(path + ": the data set holds no " + (held_out ? "held-out" : "training") + " pairs");
  BatchStream stream(reader, split, int(pairs), int(pairs), 0);
  stream.start(0, false);
  Batch b;
  stream.next(b);
  ExpertPairs e;
  e.pairs = {b.depth, b.desired_force, b.action};
  e.fingerprint = dataset_fingerprint(reader);
  e.platform = data::recorded_platform(reader.attributes());
  if (const auto sensors = reader.attributes().find("sensor_config"); sensors != reader.attributes().end())
    e.sensor_config = sensors->second;
  e.height_px = reader.shape().height;
  e.width_px = reader.shape().width;
  // the stream gave the split's pairs in file order
  e.scenario_names = reader.scenario_names();
  const data::DatasetReader::Columns columns = reader.columns();
  for (std::size_t i = 0; i < columns.split.size(); ++i) {
    if (columns.split[i] != std::int32_t(split)) continue;
    const std::int32_t s = columns.scenario[i];
    e.scenario.push_back(s >= 0 && std::size_t(s) < e.scenario_names.size() ? s : -1);
  }
  return e;
}

namespace {

std::unique_ptr<torch::optim::Optimizer> make_optimizer(const CriticConfig& c, ScoreNetwork& network) {
  if (c.adam) {
    return std::make_unique<torch::optim::Adam>(
        network->parameters(),
        torch::optim::AdamOptions(c.learning_rate).betas({c.adam_beta1, c.adam_beta2}).eps(1e-8));
  }
  return std::make_unique<torch::optim::RMSprop>(
      network->parameters(), torch::optim::RMSpropOptions(c.learning_rate).alpha(c.rmsprop_alpha).eps(1e-8));
}

void clip_weights(ScoreNetwork& network, double clip) {
  torch::NoGradGuard no_grad;
  for (auto& p : network->parameters()) p.clamp_(-clip, clip);
}

/// (1 - mix) * policy + mix * expert, row by row, as a leaf that gradients are taken at.
torch::Tensor interpolate(const torch::Tensor& policy, const torch::Tensor& expert, const torch::Tensor& mix) {
  std::vector<std::int64_t> shape(std::size_t(policy.dim()), 1);
  shape[0] = mix.size(0);
  const torch::Tensor m = mix.view(shape);
  return ((1 - m) * policy.detach() + m * expert.detach()).requires_grad_(true);
}

}  // namespace

WassersteinCritic::WassersteinCritic(const CriticConfig& config, int threads, std::uint64_t seed,
                                     const dist::Communicator* ranks)
    : config_(config),
      network_(make_score_network(config.network, seed)),
      optimizer_(make_optimizer(config, network_)),
      gradient_(network_.ptr(), threads, config.chunk_size, ranks) {
  if (config_.lipschitz == Lipschitz::Clip) clip_weights(network_, config_.clip);
}

WassersteinCritic::~WassersteinCritic() = default;

double WassersteinCritic::step(const PairTensors& policy, const PairTensors& expert, const torch::Tensor& mix) {
  const std::int64_t n = policy.size();
  if (n < 1 || expert.size() != n) throw Error("critic step: as many expert as policy pairs are needed");
  const bool penalty = config_.lipschitz == Lipschitz::GradientPenalty;
  if (penalty && (!mix.defined() || mix.size(0) != n))
    throw Error("critic step: the gradient penalty needs one mix per pair");
  // per chunk of pairs: E_expert[D] - E_policy[D] (the loss to descend), plus the penalty
  const ChunkedGradient::ChunkLoss loss = [&](torch::nn::Module& replica, std::int64_t first, std::int64_t count) {
    auto& net = dynamic_cast<ScoreNetworkImpl&>(replica);
    auto d = [&](const PairTensors& p) {
      return net.forward(p.image.narrow(0, first, count), p.desired_force.narrow(0, first, count),
                         p.action.narrow(0, first, count));
    };
    const torch::Tensor gap = d(expert).mean() - d(policy).mean();
    if (!penalty) return std::vector<torch::Tensor>{gap, -gap};
    const torch::Tensor m = mix.narrow(0, first, count);
    const std::vector<torch::Tensor> inputs{
        interpolate(policy.image.narrow(0, first, count), expert.image.narrow(0, first, count), m),
        interpolate(policy.desired_force.narrow(0, first, count), expert.desired_force.narrow(0, first, count), m),
        interpolate(policy.action.narrow(0, first, count), expert.action.narrow(0, first, count), m)};
    const torch::Tensor scores = net.forward(inputs[0], inputs[1], inputs[2]);
    const auto grads = torch::autograd::grad({scores.sum()}, inputs, {}, true, true);
    torch::Tensor squared = torch::zeros({count});
    for (const torch::Tensor& g : grads) squared = squared + g.pow(2).flatten(1).sum(1);
    const torch::Tensor norm = torch::sqrt(squared + 1e-12);
    return std::vector<torch::Tensor>{gap + config_.gradient_penalty * (norm - 1).pow(2).mean(), -gap};
  };
  const double wasserstein = gradient_.backward(n, loss).at(1);
  optimizer_->step();
  if (!penalty) clip_weights(network_, config_.clip);
  return wasserstein;
}

torch::Tensor WassersteinCritic::score(const PairTensors& pairs) {
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> parts;
  const std::int64_t n = pairs.size(), chunk = 200;
  for (std::int64_t first = 0; first < n; first += chunk) {
    const std::int64_t count = std::min(chunk, n - first);
    parts.push_back(network_->forward(pairs.image.narrow(0, first, count), pairs.desired_force.narrow(0, first, count),
                                      pairs.action.narrow(0, first, count)));
  }
  return parts.empty() ? torch::zeros({0}) : torch::cat(parts, 0);
}

double WassersteinCritic::max_abs_parameter() const {
  double m = 0.0;
  for (const auto& p : network_->parameters()) m = std::max(m, p.abs().max().item<double>());
  return m;
}

FeatureScaler FeatureScaler::fit(const torch::Tensor& features) {
  torch::NoGradGuard no_grad;
  const torch::Tensor sd = features.std(0, false, true);
  return {features.mean(0, true), torch::where(sd > 1e-8, 1.0 / sd.clamp_min(1e-8), torch::zeros_like(sd))};
}

FeatureScaler FeatureScaler::fit(const torch::Tensor& features, const torch::Tensor& group, std::int64_t groups) {
  torch::NoGradGuard no_grad;
  const FeatureScaler all = fit(features);
  std::vector<torch::Tensor> means, inverse_stds;
  for (std::int64_t g = 0; g < groups; ++g) {
    const torch::Tensor rows = (group == g).nonzero().reshape({-1});
    const FeatureScaler own = rows.numel() >= 2 ? fit(features.index_select(0, rows)) : all;
    means.push_back(own.mean);
    inverse_stds.push_back(own.inverse_std);
  }
  return {torch::cat(means, 0), torch::cat(inverse_stds, 0)};
}

torch::Tensor FeatureScaler::operator()(const torch::Tensor& features) const {
  return (features - mean[0]) * inverse_std[0];
}

torch::Tensor FeatureScaler::operator()(const torch::Tensor& features, const torch::Tensor& group) const {
  return (features - mean.index_select(0, group)) * inverse_std.index_select(0, group);
}

double roc_auc(const torch::Tensor& positive, const torch::Tensor& negative) {
  const torch::Tensor p = positive.to(torch::kDouble).reshape({-1}), q = negative.to(torch::kDouble).reshape({-1});
  if (p.numel() == 0 || q.numel() == 0) return std::numeric_limits<double>::quiet_NaN();
  // rank-sum (Mann-Whitney U) with mid-ranks for ties
  const torch::Tensor all = torch::cat({p, q});
  const auto sorted = all.sort();
  const torch::Tensor values = std::get<0>(sorted).contiguous(), order = std::get<1>(sorted).contiguous();
  const double* v = values.data_ptr<double>();
  const std::int64_t* o = order.data_ptr<std::int64_t>();
  const std::int64_t n = all.numel(), np = p.numel();
  double positive_rank_sum = 0.0;
  for (std::int64_t i = 0; i < n;) {
    std::int64_t j = i;
    while (j + 1 < n && v[j + 1] == v[i]) ++j;
    const double mid_rank = 0.5 * double(i + j) + 1.0;
    for (std::int64_t k = i; k <= j; ++k) {
      if (o[k] < np) positive_rank_sum += mid_rank;
    }
    i = j + 1;
  }
  const double u = positive_rank_sum - double(np) * double(np + 1) / 2.0;
  return u / (double(np) * double(q.numel()));
}

}  // namespace socnav::learn
