#include "socnav/learn/torchscript.h"

#include <torch/script.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "socnav/core/error.h"

namespace socnav::learn {

bool is_zip_archive(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[4] = {};
  return bool(in.read(head, 4)) && std::string(head, 4) == std::string("PK\x03\x04", 4);
}

CheckpointMeta read_torchscript_meta(const std::string& path) {
  torch::jit::ExtraFilesMap extra{{kTorchScriptContract, ""}};
  bool has_forward = false;
  try {
    has_forward = torch::jit::load(path, c10::nullopt, extra).find_method("forward").has_value();
  } catch (const c10::Error&) {
    throw Error(path + ": a ZIP archive that is no TorchScript module socnav can read (nor a socnav checkpoint, "
                       "which carries a checksum; one of an earlier socnav must be trained again)");
  }
  // LibTorch's plain archives (socnav's checkpoints before they carried a checksum) hold
  // weights and no method
  if (!has_forward) {
    throw Error(path + ": a checkpoint of an earlier socnav, without a checksum (or a LibTorch archive without a "
                       "forward method): train it again with this socnav");
  }
  const std::string& text = extra.at(kTorchScriptContract);
  const std::string how = " (docs/python.md, \"Your own policy in socnav's evaluation\")";
  if (text.empty()) {
    throw Error(path + ": a TorchScript module without its observation contract: save it with the extra file " +
                std::string(kTorchScriptContract) + how);
  }
  const std::string where = path + " (" + kTorchScriptContract + ")";
  CheckpointMeta m;
  m.kind = "torchscript";
  try {
    const nlohmann::json c = nlohmann::json::parse(text);
    if (c.value("format", "") != kTorchScriptFormat) {
      throw Error(where + ": format is not '" + kTorchScriptFormat + "'" + how);
    }
    m.model.width_px = c.at("width_px").get<int>();
    m.model.height_px = c.at("height_px").get<int>();
    m.platform = c.at("platform").get<std::string>();
    m.sensor_config = c.at("sensor_config").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(where + ": not a contract socnav can read (" + std::string(e.what()) + ")" + how);
  }
  if (m.model.width_px < 1 || m.model.width_px > 8192 || m.model.height_px < 1 || m.model.height_px > 8192) {
    throw Error(where + ": width_px and height_px must be within [1, 8192]");
  }
  if (m.platform.empty() || m.sensor_config.empty()) {
    throw Error(where + ": platform and sensor_config must hold the YAML of the data set it learned from" + how);
  }
  return m;
}

}  // namespace socnav::learn
