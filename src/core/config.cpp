#include "socnav/core/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/core/text.h"

namespace socnav {

struct ConfigNode::Impl {
  std::string file;
  std::string path;
  YAML::Node node;
  // keys read so far, shared by copies of the same node
  std::shared_ptr<std::set<std::string>> read_keys = std::make_shared<std::set<std::string>>();
};

namespace {

std::string join_key(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

template <typename T>
std::string format_value(const T& v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

/// No config holds more than a few hundred nodes; an alias bomb (ten aliases of ten
/// aliases of ...) expands to billions, and every walk over it would hang.
constexpr int kMaxYamlNodes = 100000;
constexpr std::size_t kMaxYamlBytes = std::size_t(1) << 20;

/// One walk over a parsed text, aliases expanded, bounded by kMaxYamlNodes: every map key
/// a plain scalar, none repeated (yaml-cpp keeps both entries of a repeated key and reads
/// the first: a silent surprise).
class ShapeCheck {
 public:
  explicit ShapeCheck(const std::string& file) : file_(file) {}

  void walk(const YAML::Node& node, const std::string& path) {
    if (++visited_ > kMaxYamlNodes) {
      throw Error(file_ + ": more than " + std::to_string(kMaxYamlNodes) +
                  " YAML nodes with its aliases expanded (aliases of aliases?)");
    }
    if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) walk(node[i], path + "[" + std::to_string(i) + "]");
      return;
    }
    if (!node.IsMap()) return;
    std::map<std::string, int> seen;  // key -> line
    for (const auto& entry : node) {
      const int line = entry.first.Mark().line + 1;
      if (!entry.first.IsScalar()) {
        throw Error(file_ + ": " + (path.empty() ? "the top level" : path) + " has a key that is not a name (a " +
                    (entry.first.IsMap() ? "map" : entry.first.IsSequence() ? "list" : "null") + ", line " +
                    std::to_string(line) + ")");
      }
      const std::string key = entry.first.Scalar();
      if (const auto it = seen.find(key); it != seen.end()) {
        throw Error(file_ + ": " + join_key(path, key) + " appears twice (lines " + std::to_string(it->second) +
                    " and " + std::to_string(line) + ")");
      }
      seen[key] = line;
      walk(entry.second, join_key(path, key));
    }
  }

 private:
  std::string file_;
  int visited_ = 0;
};

/// Every YAML text socnav reads, parsed and checked (ShapeCheck) or refused with one line
/// naming `origin`: at most 1 MiB, nesting bounded by yaml-cpp's own depth guard.
YAML::Node load_yaml(const std::string& text, const std::string& origin) {
  if (text.size() > kMaxYamlBytes) {
    throw Error(origin + ": " + std::to_string(text.size()) + " bytes of YAML, more than the 1 MiB a config may have");
  }
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(origin + ": malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  ShapeCheck(origin).walk(node, "");
  return node;
}

void require_map(const YAML::Node& node, const std::string& file) {
  if (!node.IsMap()) throw Error(file + ": expected a map of keys at the top level");
}

/// The candidate closest to `word` when it is close enough to be a typo of it, else "".
std::string nearest(const std::string& word, const std::set<std::string>& candidates) {
  // short keys (x, y, n) are too alike to guess between
  if (word.size() < 4) return "";
  return nearest_word(word, {candidates.begin(), candidates.end()}, 4);
}

}  // namespace

ConfigNode::ConfigNode(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ConfigNode::~ConfigNode() = default;
ConfigNode::ConfigNode(const ConfigNode& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
ConfigNode& ConfigNode::operator=(const ConfigNode& other) {
  impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}

ConfigNode ConfigNode::load_file(const std::string& path) {
  YAML::Node node = load_yaml(read_file(path, kMaxYamlBytes), path);
  require_map(node, path);
  return ConfigNode(std::make_unique<Impl>(Impl{path, "", node}));
}

ConfigNode ConfigNode::parse(const std::string& text, const std::string& origin) {
  YAML::Node node = load_yaml(text, origin);
  require_map(node, origin);
  return ConfigNode(std::make_unique<Impl>(Impl{origin, "", node}));
}

const std::string& ConfigNode::file() const { return impl_->file; }
const std::string& ConfigNode::path() const { return impl_->path; }

void ConfigNode::fail(const std::string& key, const std::string& reason) const {
  throw Error(impl_->file + ": " + join_key(impl_->path, key) + " " + reason);
}

bool ConfigNode::has(const std::string& key) const {
  impl_->read_keys->insert(key);
  return bool(impl_->node[key]);
}

namespace {

YAML::Node required(const ConfigNode& self, const YAML::Node& node, const std::string& key,
                    const std::set<std::string>& known) {
  YAML::Node value = node[key];
  if (value) return value;
  // a missing key is most often a mistyped one, or one without its unit (max_speed for
  // max_speed_mps): name that rather than the absence
  for (const auto& entry : node) {
    const std::string present = entry.first.as<std::string>();
    if (known.count(present)) continue;
    const bool unit_left_out =
        key.rfind(present + "_", 0) == 0 && key.find('_', present.size() + 1) == std::string::npos;
    if (unit_left_out || nearest(present, {key}) == key) {
      self.fail(present, "is not a known key here (did you mean " + key + "?)");
    }
  }
  self.fail(key, "is missing");
}

template <typename T>
T scalar_as(const ConfigNode& self, const YAML::Node& value, const std::string& key, const char* what) {
  if (!value.IsScalar()) self.fail(key, std::string("must be ") + what);
  try {
    return value.as<T>();
  } catch (const YAML::Exception&) {
    self.fail(key, "= '" + value.Scalar() + "' is not " + what);
  }
}

double checked_number(const ConfigNode& self, const YAML::Node& value, const std::string& key, double lo, double hi) {
  const double v = scalar_as<double>(self, value, key, "a number");
  if (!std::isfinite(v) || v < lo || v > hi) {
    self.fail(key, "= " + value.Scalar() + " is outside the allowed range [" + format_value(lo) + ", " +
                       format_value(hi) + "]");
  }
  return v;
}

}  // namespace

ConfigNode ConfigNode::child(const std::string& key) const {
  impl_->read_keys->insert(key);
  YAML::Node value = required(*this, impl_->node, key, *impl_->read_keys);
  if (!value.IsMap()) fail(key, "must be a map of keys");
  auto impl = std::make_unique<Impl>();
  impl->file = impl_->file;
  impl->path = join_key(impl_->path, key);
  impl->node = value;
  return ConfigNode(std::move(impl));
}

std::vector<ConfigNode> ConfigNode::children(const std::string& key) const {
  impl_->read_keys->insert(key);
  std::vector<ConfigNode> out;
  YAML::Node value = impl_->node[key];
  if (!value) return out;
  if (!value.IsSequence()) fail(key, "must be a list");
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string item_key = key + "[" + std::to_string(i) + "]";
    if (!value[i].IsMap()) fail(item_key, "must be a map of keys");
    auto impl = std::make_unique<Impl>();
    impl->file = impl_->file;
    impl->path = join_key(impl_->path, item_key);
    impl->node = value[i];
    out.push_back(ConfigNode(std::move(impl)));
  }
  return out;
}

double ConfigNode::number(const std::string& key, double lo, double hi) const {
  impl_->read_keys->insert(key);
  return checked_number(*this, required(*this, impl_->node, key, *impl_->read_keys), key, lo, hi);
}

double ConfigNode::number(const std::string& key, double lo, double hi, double fallback) const {
  return has(key) ? number(key, lo, hi) : fallback;
}

std::int64_t ConfigNode::integer(const std::string& key, std::int64_t lo, std::int64_t hi) const {
  impl_->read_keys->insert(key);
  const YAML::Node value = required(*this, impl_->node, key, *impl_->read_keys);
  const auto v = scalar_as<std::int64_t>(*this, value, key, "an integer");
  if (v < lo || v > hi) {
    fail(key,
         "= " + value.Scalar() + " is outside the allowed range [" + format_value(lo) + ", " + format_value(hi) + "]");
  }
  return v;
}

std::int64_t ConfigNode::integer(const std::string& key, std::int64_t lo, std::int64_t hi,
                                 std::int64_t fallback) const {
  return has(key) ? integer(key, lo, hi) : fallback;
}

bool ConfigNode::boolean(const std::string& key) const {
  impl_->read_keys->insert(key);
  return scalar_as<bool>(*this, required(*this, impl_->node, key, *impl_->read_keys), key, "true or false");
}

bool ConfigNode::boolean(const std::string& key, bool fallback) const { return has(key) ? boolean(key) : fallback; }

std::string ConfigNode::text(const std::string& key) const {
  impl_->read_keys->insert(key);
  return scalar_as<std::string>(*this, required(*this, impl_->node, key, *impl_->read_keys), key, "a text");
}

std::string ConfigNode::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

std::string ConfigNode::choice(const std::string& key, const std::vector<std::string>& allowed) const {
  const std::string v = text(key);
  for (const auto& a : allowed) {
    if (a == v) return v;
  }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  fail(key, "= '" + v + "' is not one of: " + list);
}

std::string ConfigNode::choice(const std::string& key, const std::vector<std::string>& allowed,
                               const std::string& fallback) const {
  return has(key) ? choice(key, allowed) : fallback;
}

std::vector<double> ConfigNode::numbers(const std::string& key, std::size_t count, double lo, double hi) const {
  impl_->read_keys->insert(key);
  const YAML::Node value = required(*this, impl_->node, key, *impl_->read_keys);
  if (!value.IsSequence() || value.size() != count) {
    fail(key, "must be a list of " + std::to_string(count) + " numbers");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) {
    out.push_back(checked_number(*this, value[i], key + "[" + std::to_string(i) + "]", lo, hi));
  }
  return out;
}

std::vector<std::vector<double>> ConfigNode::number_rows(const std::string& key, std::size_t columns, double lo,
                                                         double hi) const {
  impl_->read_keys->insert(key);
  std::vector<std::vector<double>> rows;
  const YAML::Node value = impl_->node[key];
  if (!value) return rows;
  if (!value.IsSequence()) fail(key, "must be a list of rows of " + std::to_string(columns) + " numbers");
  for (std::size_t r = 0; r < value.size(); ++r) {
    const std::string row_key = key + "[" + std::to_string(r) + "]";
    if (!value[r].IsSequence() || value[r].size() != columns) {
      fail(row_key, "must be a list of " + std::to_string(columns) + " numbers");
    }
    std::vector<double> row;
    for (std::size_t c = 0; c < columns; ++c) {
      row.push_back(checked_number(*this, value[r][c], row_key + "[" + std::to_string(c) + "]", lo, hi));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<std::string> ConfigNode::texts(const std::string& key) const {
  impl_->read_keys->insert(key);
  std::vector<std::string> out;
  const YAML::Node value = impl_->node[key];
  if (!value) return out;
  if (!value.IsSequence()) fail(key, "must be a list of texts");
  for (std::size_t i = 0; i < value.size(); ++i) {
    out.push_back(scalar_as<std::string>(*this, value[i], key + "[" + std::to_string(i) + "]", "a text"));
  }
  return out;
}

namespace {

/// `value` taken relative to the folder of `file`, when it is a relative path and the node
/// came from a file (not from text given in a test or built in).
std::string relative_to_file(const std::string& value, const std::string& file) {
  namespace fs = std::filesystem;
  if (!is_file_reference(value) || fs::path(value).is_absolute() || !fs::is_regular_file(file)) return value;
  return (fs::path(file).parent_path() / value).lexically_normal().string();
}

}  // namespace

bool is_file_reference(const std::string& name_or_path) {
  const std::string ext = std::filesystem::path(name_or_path).extension().string();
  return name_or_path.find('/') != std::string::npos || ext == ".yaml" || ext == ".yml";
}

std::string ConfigNode::reference(const std::string& key) const { return relative_to_file(text(key), file()); }

std::string ConfigNode::reference(const std::string& key, const std::string& fallback) const {
  return has(key) ? reference(key) : fallback;
}

std::vector<std::string> ConfigNode::references(const std::string& key) const {
  std::vector<std::string> out = texts(key);
  for (std::string& v : out) v = relative_to_file(v, file());
  return out;
}

std::vector<std::string> ConfigNode::one_or_more_references(const std::string& key) const {
  std::vector<std::string> out = one_or_more_texts(key);
  for (std::string& v : out) v = relative_to_file(v, file());
  return out;
}

namespace {

void collect_references(const YAML::Node& node, const std::string& file, std::vector<std::string>& found) {
  if (node.IsMap()) {
    for (const auto& entry : node) collect_references(entry.second, file, found);
  } else if (node.IsSequence()) {
    for (const auto& element : node) collect_references(element, file, found);
  } else if (node.IsScalar()) {
    const std::string path = relative_to_file(node.Scalar(), file);
    if (!is_file_reference(node.Scalar()) || !std::filesystem::is_regular_file(path)) return;
    if (std::find(found.begin(), found.end(), path) != found.end()) return;
    found.push_back(path);
    const std::string ext = std::filesystem::path(path).extension().string();
    if (ext != ".yaml" && ext != ".yml") return;
    YAML::Node node;
    try {
      node = YAML::Load(read_file(path, kMaxYamlBytes));
    } catch (const YAML::Exception&) {
      // not YAML after all: its bytes are in the fingerprint, there is nothing to follow
      return;
    }
    ShapeCheck(path).walk(node, "");
    collect_references(node, path, found);
  }
}

}  // namespace

namespace {

/// `over` laid over `base`: maps merged key by key, anything else replaced.
YAML::Node merged(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& entry : over) {
    const std::string key = entry.first.Scalar();
    out[key] = out[key] ? merged(out[key], entry.second) : YAML::Clone(entry.second);
  }
  return out;
}

YAML::Node resolved_node(const std::string& text, const std::string& origin, std::vector<std::string>& chain) {
  YAML::Node node = load_yaml(text, origin);
  require_map(node, origin);
  if (!node["base"]) return node;
  if (!node["base"].IsScalar()) throw Error(origin + ": base must name one config file");
  const std::string file = relative_to_file(node["base"].Scalar(), origin);
  const std::string normal = std::filesystem::path(file).lexically_normal().string();
  if (std::find(chain.begin(), chain.end(), normal) != chain.end()) {
    throw Error(origin + ": base " + node["base"].Scalar() + " leads back to itself");
  }
  if (!std::filesystem::is_regular_file(file)) {
    throw Error(origin + ": base " + node["base"].Scalar() + " is no file (" + file + ")");
  }
  chain.push_back(normal);
  const YAML::Node below = resolved_node(read_file(file, kMaxYamlBytes), file, chain);
  node.remove("base");
  return merged(below, node);
}

}  // namespace

std::string resolve_base(const std::string& text, const std::string& origin) {
  const YAML::Node top = load_yaml(text, origin);
  // anything but a map is for the parser after this to refuse
  if (!top.IsMap() || !top["base"]) return text;
  std::vector<std::string> chain{std::filesystem::path(origin).lexically_normal().string()};
  YAML::Emitter out;
  out << resolved_node(text, origin, chain);
  return std::string(out.c_str()) + "\n";
}

std::vector<std::string> referenced_files(const std::string& path) {
  // the file itself counts as seen, so that a file naming it back ends the walk
  const std::string self = std::filesystem::path(path).lexically_normal().string();
  std::vector<std::string> found{self};
  collect_references(load_yaml(read_file(path, kMaxYamlBytes), path), path, found);
  found.erase(found.begin());
  return found;
}

std::vector<std::string> ConfigNode::one_or_more_texts(const std::string& key) const {
  const YAML::Node value = required(*this, impl_->node, key, *impl_->read_keys);
  if (!value.IsSequence()) return {text(key)};
  std::vector<std::string> out = texts(key);
  if (out.empty()) fail(key, "must name at least one");
  return out;
}

std::vector<std::int64_t> ConfigNode::integers(const std::string& key, std::int64_t lo, std::int64_t hi) const {
  impl_->read_keys->insert(key);
  const YAML::Node value = required(*this, impl_->node, key, *impl_->read_keys);
  if (!value.IsSequence()) fail(key, "must be a list of integers");
  std::vector<std::int64_t> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string item_key = key + "[" + std::to_string(i) + "]";
    const auto v = scalar_as<std::int64_t>(*this, value[i], item_key, "an integer");
    if (v < lo || v > hi) {
      fail(item_key, "= " + value[i].Scalar() + " is outside the allowed range [" + format_value(lo) + ", " +
                         format_value(hi) + "]");
    }
    out.push_back(v);
  }
  return out;
}

Interval ConfigNode::interval(const std::string& key, double min, double max) const {
  impl_->read_keys->insert(key);
  const YAML::Node value = required(*this, impl_->node, key, *impl_->read_keys);
  if (value.IsScalar()) {
    const double v = number(key, min, max);
    return {v, v};
  }
  if (!value.IsSequence() || value.size() != 2) fail(key, "must be a number or a pair [lo, hi]");
  const std::vector<double> pair = numbers(key, 2, min, max);
  if (pair[0] > pair[1]) fail(key, "= [" + format_value(pair[0]) + ", " + format_value(pair[1]) + "] has lo > hi");
  return {pair[0], pair[1]};
}

Interval ConfigNode::interval(const std::string& key, double min, double max, Interval fallback) const {
  return has(key) ? interval(key, min, max) : fallback;
}

void ConfigNode::reject_unknown_keys() const {
  for (const auto& entry : impl_->node) {
    const std::string key = entry.first.as<std::string>();
    if (impl_->read_keys->count(key)) continue;
    const std::string hint = nearest(key, *impl_->read_keys);
    fail(key,
         hint.empty() ? "is not a known key here (a typo?)" : "is not a known key here (did you mean " + hint + "?)");
  }
}

namespace {

std::string describe(const YAML::Node& n) {
  if (!n) return "(absent)";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << n;
  return out.c_str();
}

bool same_scalar(const std::string& a, const std::string& b) {
  if (a == b) return true;
  try {
    std::size_t ia = 0, ib = 0;
    const double x = std::stod(a, &ia), y = std::stod(b, &ib);
    return ia == a.size() && ib == b.size() && x == y;
  } catch (const std::exception&) {
    return false;
  }
}

YamlDifference compare(const YAML::Node& a, const YAML::Node& b, const std::string& path) {
  const YamlDifference differ{true, path, describe(a), describe(b)};
  if (!a || !b || a.Type() != b.Type()) return (!a && !b) ? YamlDifference{} : differ;
  if (a.IsScalar()) return same_scalar(a.Scalar(), b.Scalar()) ? YamlDifference{} : differ;
  if (a.IsSequence()) {
    if (a.size() != b.size()) return differ;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const YamlDifference d = compare(a[i], b[i], path + "[" + std::to_string(i) + "]");
      if (d.differs) return d;
    }
    return {};
  }
  if (a.IsMap()) {
    std::set<std::string> keys;
    for (const auto& e : a) keys.insert(e.first.as<std::string>());
    for (const auto& e : b) keys.insert(e.first.as<std::string>());
    for (const std::string& k : keys) {
      const YamlDifference d = compare(a[k], b[k], join_key(path, k));
      if (d.differs) return d;
    }
  }
  return {};
}

}  // namespace

YamlDifference yaml_difference(const std::string& first, const std::string& second,
                               const std::vector<std::string>& ignored) {
  try {
    YAML::Node a = YAML::Load(first), b = YAML::Load(second);
    ShapeCheck("the stored config").walk(a, "");
    ShapeCheck("the given config").walk(b, "");
    for (const std::string& key : ignored) {
      if (a.IsMap()) a.remove(key);
      if (b.IsMap()) b.remove(key);
    }
    return compare(a, b, "");
  } catch (const YAML::Exception&) {
    // not YAML after all: only identical texts are the same
    return first == second ? YamlDifference{} : YamlDifference{true, "", first, second};
  }
}

void require_resumable_config(const std::string& checkpoint, const std::string& stored, const std::string& given,
                              const std::vector<std::string>& may_change) {
  const YamlDifference d = yaml_difference(stored, given, may_change);
  if (!d.differs) return;
  std::string keys;
  for (std::size_t i = 0; i < may_change.size(); ++i) {
    keys += (i == 0 ? "" : i + 1 == may_change.size() ? " and " : ", ") + may_change[i];
  }
  throw Error(checkpoint + ": the run was made with another config (" + d.key + ": " + d.first + " there, " + d.second +
              " now); only " + keys + " may change on --resume");
}

}  // namespace socnav
