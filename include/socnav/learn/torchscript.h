#pragma once
/// @file
/// Policies trained outside socnav: a TorchScript module (`torch.jit.script` or `trace` of
/// PyTorch) whose `forward(depth, desired_force)` takes float32 depth frames [N, H, W] in
/// metres (0 where the camera has no return) and desired forces [N, 2] (socnav's
/// observation) and returns actions [N, 2] (velocity in the robot frame over the top
/// speed). It carries its observation contract in the archive's extra file
/// `socnav_contract.json` (docs/python.md): {"format": "socnav-torchscript-policy",
/// "width_px", "height_px", "platform": YAML, "sensor_config": YAML}. No LibTorch here.

#include <string>

#include "socnav/learn/checkpoint_meta.h"

namespace socnav::learn {

/// The extra file that holds the contract, and its format's name.
inline constexpr const char* kTorchScriptContract = "socnav_contract.json";
inline constexpr const char* kTorchScriptFormat = "socnav-torchscript-policy";

/// True when `path` is a ZIP archive (a TorchScript module, or a checkpoint of an earlier
/// socnav), not one of socnav's checksummed checkpoints.
bool is_zip_archive(const std::string& path);

/// The contract of a TorchScript policy as checkpoint metadata: kind "torchscript", the
/// input size, the platform and the sensor config. Throws socnav::Error naming the file
/// when it is no TorchScript module or carries no valid contract.
CheckpointMeta read_torchscript_meta(const std::string& path);

}  // namespace socnav::learn
