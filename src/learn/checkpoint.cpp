#include "socnav/learn/checkpoint.h"

#include <filesystem>
#include <sstream>

#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/core/sectioned_file.h"
#include "socnav/learn/torchscript.h"

namespace socnav::learn {
namespace {

constexpr const char* kFormat = "socnav-checkpoint";
constexpr std::int64_t kVersion = 1;

std::string read_string(torch::serialize::InputArchive& a, const std::string& key, const std::string& path) {
  c10::IValue v;
  if (!a.try_read(key, v) || !v.isString()) throw Error(path + ": checkpoint has no '" + key + "' entry");
  return v.toStringRef();
}

std::int64_t read_int(torch::serialize::InputArchive& a, const std::string& key, const std::string& path) {
  c10::IValue v;
  if (!a.try_read(key, v) || !v.isInt()) throw Error(path + ": checkpoint has no '" + key + "' entry");
  return v.toInt();
}

double read_double(torch::serialize::InputArchive& a, const std::string& key, const std::string& path) {
  c10::IValue v;
  if (!a.try_read(key, v) || !v.isDouble()) throw Error(path + ": checkpoint has no '" + key + "' entry");
  return v.toDouble();
}

const SectionedFileKind& checkpoint_file_kind() {
  static const SectionedFileKind kind{"socnav-checkpoint", 1, {"kind", "archive"}, "checkpoint",
                                      "not a socnav checkpoint (train-bc and train-gail write them)",
                                      "train it again with this socnav"};
  return kind;
}

/// The checkpoint's archive, after its checksum: LibTorch reads no byte before it holds.
torch::serialize::InputArchive open_archive(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such checkpoint");
  const std::string file = read_file(path);
  // a ZIP archive: what socnav wrote before its checkpoints carried a checksum
  if (file.rfind("PK\x03\x04", 0) == 0) {
    throw Error(path + ": a checkpoint of an earlier socnav, without a checksum: train it again with this socnav");
  }
  const std::vector<std::string> sections = read_sectioned_file(file, checkpoint_file_kind(), path);
  torch::serialize::InputArchive archive;
  try {
    std::istringstream in(sections[1]);
    archive.load_from(in);
  } catch (const c10::Error&) {
    throw Error(path + ": not a readable checkpoint (its archive is not LibTorch's)");
  }
  return archive;
}

std::vector<std::vector<double>> read_rows(torch::serialize::InputArchive& a, const std::string& key) {
  std::vector<std::vector<double>> rows;
  torch::Tensor t;
  if (a.try_read(key, t) && t.numel() > 0) {
    const torch::Tensor h = t.to(torch::kDouble).contiguous();
    for (std::int64_t r = 0; r < h.size(0); ++r) {
      const double* row = h[r].data_ptr<double>();
      rows.emplace_back(row, row + h.size(1));
    }
  }
  return rows;
}

void write_rows(torch::serialize::OutputArchive& archive, const std::string& key,
                const std::vector<std::vector<double>>& rows) {
  if (rows.empty()) return;
  const auto cols = std::int64_t(rows.front().size());
  torch::Tensor h = torch::empty({std::int64_t(rows.size()), cols}, torch::kDouble);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::copy(rows[r].begin(), rows[r].end(), h[std::int64_t(r)].data_ptr<double>());
  }
  archive.write(key, h);
}

CheckpointMeta read_meta(torch::serialize::InputArchive& a, const std::string& path) {
  c10::IValue format;
  if (!a.try_read("format", format) || !format.isString() || format.toStringRef() != kFormat) {
    throw Error(path + ": not a socnav checkpoint");
  }
  const std::int64_t version = read_int(a, "version", path);
  if (version != kVersion) {
    throw Error(path + ": checkpoint format version " + std::to_string(version) + ", this socnav reads version " +
                std::to_string(kVersion));
  }
  CheckpointMeta m;
  m.kind = read_string(a, "kind", path);
  m.epoch = read_int(a, "epoch", path);
  m.config = read_string(a, "config", path);
  m.data_fingerprint = read_string(a, "data_fingerprint", path);
  // absent from the checkpoints of socnav before it recorded them: unknown
  for (auto [key, field] : {std::pair{"platform", &m.platform}, {"sensor_config", &m.sensor_config}}) {
    c10::IValue v;
    if (a.try_read(key, v) && v.isString()) *field = v.toStringRef();
  }
  m.best_eval = read_double(a, "best_eval", path);
  m.best_epoch = read_int(a, "best_epoch", path);
  m.model.height_px = int(read_int(a, "model/height_px", path));
  m.model.width_px = int(read_int(a, "model/width_px", path));
  m.model.stem_channels = int(read_int(a, "model/stem_channels", path));
  m.model.stream_channels = int(read_int(a, "model/stream_channels", path));
  m.model.hidden = int(read_int(a, "model/hidden", path));
  m.model.max_depth_m = read_double(a, "model/max_depth_m", path);
  m.model.initial_log_std = read_double(a, "model/initial_log_std", path);
  m.history = read_rows(a, "history");
  // absent from checkpoints of runs that stopped only between epochs
  c10::IValue batch;
  if (a.try_read("batch", batch) && batch.isInt()) m.batch = batch.toInt();
  m.partial = read_rows(a, "partial");
  return m;
}

bool same_shape(const GeneratorConfig& a, const GeneratorConfig& b) {
  return a.height_px == b.height_px && a.width_px == b.width_px && a.stem_channels == b.stem_channels &&
         a.stream_channels == b.stream_channels && a.hidden == b.hidden;
}

}  // namespace

namespace {

/// Every stored tensor of `module` (and of its children, in their own archives, as
/// Module::load reads them) has the shape and type the module's has and is finite:
/// LibTorch's load would convert another type silently and take another shape.
void check_stored_tensors(const torch::nn::Module& module, torch::serialize::InputArchive& archive,
                          const std::string& path, const std::string& prefix) {
  const auto check = [&](const std::string& name, const torch::Tensor& expected, bool is_buffer) {
    torch::Tensor stored;
    const std::string what = "weight '" + prefix + name + "'";
    if (!archive.try_read(name, stored, is_buffer)) throw Error(path + ": " + what + " is missing");
    if (stored.scalar_type() != expected.scalar_type()) {
      throw Error(path + ": " + what + " is " + c10::toString(stored.scalar_type()) + ", not " +
                  c10::toString(expected.scalar_type()));
    }
    if (stored.sizes() != expected.sizes()) throw Error(path + ": " + what + " has another shape than the network's");
    if (stored.is_floating_point() && !torch::isfinite(stored).all().item<bool>()) {
      throw Error(path + ": " + what + " is not finite (NaN or inf)");
    }
  };
  for (const auto& p : module.named_parameters(/*recurse=*/false)) check(p.key(), p.value(), false);
  for (const auto& b : module.named_buffers(/*recurse=*/false)) check(b.key(), b.value(), true);
  for (const auto& child : module.named_children()) {
    torch::serialize::InputArchive sub;
    if (!archive.try_read(child.key(), sub)) throw Error(path + ": layer '" + prefix + child.key() + "' is missing");
    check_stored_tensors(*child.value(), sub, path, prefix + child.key() + ".");
  }
}

}  // namespace

void load_module(torch::nn::Module& module, torch::serialize::InputArchive& archive, const std::string& path) {
  try {
    check_stored_tensors(module, archive, path, "");
    module.load(archive);
  } catch (const c10::Error& e) {
    throw Error(path + ": the weights do not fit the network: " + e.what_without_backtrace());
  }
}

void save_checkpoint(const std::string& path, Generator& model, torch::optim::Optimizer* optimizer,
                     const CheckpointMeta& meta, const ExtraWriter& extra) {
  torch::serialize::OutputArchive archive;
  archive.write("format", c10::IValue(std::string(kFormat)));
  archive.write("version", c10::IValue(kVersion));
  archive.write("kind", c10::IValue(meta.kind));
  archive.write("epoch", c10::IValue(meta.epoch));
  archive.write("config", c10::IValue(meta.config));
  archive.write("data_fingerprint", c10::IValue(meta.data_fingerprint));
  archive.write("platform", c10::IValue(meta.platform));
  archive.write("sensor_config", c10::IValue(meta.sensor_config));
  archive.write("best_eval", c10::IValue(meta.best_eval));
  archive.write("best_epoch", c10::IValue(meta.best_epoch));
  const GeneratorConfig& g = model->config();
  archive.write("model/height_px", c10::IValue(std::int64_t(g.height_px)));
  archive.write("model/width_px", c10::IValue(std::int64_t(g.width_px)));
  archive.write("model/stem_channels", c10::IValue(std::int64_t(g.stem_channels)));
  archive.write("model/stream_channels", c10::IValue(std::int64_t(g.stream_channels)));
  archive.write("model/hidden", c10::IValue(std::int64_t(g.hidden)));
  archive.write("model/max_depth_m", c10::IValue(g.max_depth_m));
  archive.write("model/initial_log_std", c10::IValue(g.initial_log_std));
  write_rows(archive, "history", meta.history);
  archive.write("batch", c10::IValue(meta.batch));
  write_rows(archive, "partial", meta.partial);
  torch::serialize::OutputArchive model_archive;
  model->save(model_archive);
  archive.write("model", model_archive);
  if (optimizer) {
    torch::serialize::OutputArchive optimizer_archive;
    optimizer->save(optimizer_archive);
    archive.write("optimizer", optimizer_archive);
  }
  if (extra) extra(archive);
  // in memory first: LibTorch's writer aborts the process on a full disk
  std::ostringstream bytes;
  try {
    archive.save_to(bytes);
  } catch (const c10::Error& e) {
    throw Error(path + ": cannot serialise the checkpoint: " + e.what_without_backtrace());
  }
  write_file_atomically(path, sectioned_file(checkpoint_file_kind().magic, checkpoint_file_kind().version,
                                             {{"kind", meta.kind}, {"archive", bytes.str()}}));
}

CheckpointMeta read_checkpoint_meta(const std::string& path) {
  if (std::filesystem::is_regular_file(path) && is_zip_archive(path)) return read_torchscript_meta(path);
  torch::serialize::InputArchive archive = open_archive(path);
  return read_meta(archive, path);
}

CheckpointMeta load_checkpoint(const std::string& path, Generator& model, torch::optim::Optimizer* optimizer,
                               const ExtraReader& extra) {
  torch::serialize::InputArchive archive = open_archive(path);
  const CheckpointMeta meta = read_meta(archive, path);
  if (!same_shape(meta.model, model->config())) {
    throw Error(path + ": checkpoint holds a model for " + std::to_string(meta.model.width_px) + " x " +
                std::to_string(meta.model.height_px) + " images with " + std::to_string(meta.model.stream_channels) +
                " stream channels and " + std::to_string(meta.model.hidden) + " hidden units, not the one configured");
  }
  torch::serialize::InputArchive model_archive;
  if (!archive.try_read("model", model_archive)) throw Error(path + ": checkpoint has no model");
  load_module(*model, model_archive, path);
  try {
    if (optimizer) {
      torch::serialize::InputArchive optimizer_archive;
      if (!archive.try_read("optimizer", optimizer_archive)) throw Error(path + ": checkpoint has no optimizer state");
      optimizer->load(optimizer_archive);
    }
    if (extra) extra(archive);
  } catch (const c10::Error& e) {
    throw Error(path + ": checkpoint does not fit the model: " + e.what_without_backtrace());
  }
  return meta;
}

Generator load_generator(const std::string& path) {
  const CheckpointMeta meta = read_checkpoint_meta(path);
  if (meta.kind == "torchscript") {
    throw Error(path + ": a TorchScript policy, not a socnav generator checkpoint: evaluate runs it; training, "
                       "export and the policy file need a checkpoint of train-bc or train-gail");
  }
  Generator model(meta.model);
  load_checkpoint(path, model, nullptr);
  return model;
}

}  // namespace socnav::learn
