#include "socnav/learn/model_info.h"

#include <algorithm>
#include <chrono>

#include "socnav/learn/checkpoint.h"
#include "socnav/learn/generator.h"

namespace socnav::learn {
namespace {

ModelInfo describe_model(Generator& g, int threads) {
  ModelInfo info;
  info.config = g->config();
  info.parameters = parameter_count(*g);
  for (const auto& child : g->named_children())
    info.parameters_by_layer.emplace_back(child.key(), parameter_count(*child.value()));
  info.parameters_by_layer.emplace_back("log_std", g->log_std().numel());
  info.flops = g->flops();
  torch::set_num_threads(threads);
  torch::NoGradGuard no_grad;
  g->eval();
  const torch::Tensor depth = torch::rand({1, 1, info.config.height_px, info.config.width_px}) * 3.5;
  const torch::Tensor desired = torch::rand({1, 2});
  for (int i = 0; i < 20; ++i) g->forward(depth, desired);  // warm-up: oneDNN builds its kernels
  std::vector<double> ms;
  for (int i = 0; i < 200; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    g->forward(depth, desired);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(ms.begin(), ms.begin() + long(ms.size() / 2), ms.end());
  info.latency_ms = ms[ms.size() / 2];
  info.latency_runs = int(ms.size());
  return info;
}

}  // namespace

ModelInfo describe(const GeneratorConfig& config, int threads) {
  Generator g(config);
  return describe_model(g, threads);
}

ModelInfo describe_checkpoint(const std::string& path, int threads) {
  Generator g = load_generator(path);
  return describe_model(g, threads);
}

}  // namespace socnav::learn
