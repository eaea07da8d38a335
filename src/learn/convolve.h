#pragma once
// Convolution helpers shared by the networks of learn (the generator, the critic, the value network).

#include <torch/torch.h>

namespace socnav::learn {

/// A square convolution with "same"-style padding (kernel / 2).
inline torch::nn::Conv2d conv(int in, int out, int kernel, int stride) {
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, kernel).stride(stride).padding(kernel / 2));
}

/// Output size of `conv(..., kernel, stride)` along one axis.
inline int conv_out(int size, int kernel, int stride) { return (size + 2 * (kernel / 2) - kernel) / stride + 1; }

// LibTorch 1.13 on this CPU picks slow paths for two cases that matter here: batches
// under 16 go to its im2col convolution (0.35 ms for one 16->24 layer, against 0.04 ms in
// oneDNN), and oneDNN itself is slow for a single input channel (the stem: 18 ms forward
// for a batch of 64, against 2 ms through im2col and OpenBLAS; a training step takes half
// the time). Route those two by hand.
inline torch::Tensor convolve(torch::nn::Conv2d& conv, const torch::Tensor& x) {
  const auto& o = conv->options;
  const auto& padding = c10::get<torch::ExpandingArray<2>>(o.padding());
  if (o.in_channels() == 1) {
    return at::thnn_conv2d(x, conv->weight, *o.kernel_size(), conv->bias, *o.stride(), *padding);
  }
  if (x.size(0) >= 16 || torch::GradMode::is_enabled() || !at::hasMKLDNN()) return conv->forward(x);
  return at::mkldnn_convolution(x, conv->weight, conv->bias, *padding, *o.stride(), *o.dilation(), o.groups());
}

}  // namespace socnav::learn
