#pragma once
/// @file
/// Reading configuration files. YAML is parsed here and nowhere else; modules read
/// their `XConfig` structs through `ConfigNode`, whose every accessor checks type and
/// range and throws `socnav::Error` naming the file, the key and the allowed range:
///   configs/sim/paper.yaml: social_force.k_soc = -1 is outside the allowed range [0, 1000]

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace socnav {

/// A closed interval; a scenario draws uniformly from it (lo == hi is a fixed value).
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
};

class ConfigNode {
 public:
  /// Parses a YAML file whose top level is a map.
  static ConfigNode load_file(const std::string& path);
  /// Parses YAML text; `origin` names it in errors (tests, embedded presets).
  static ConfigNode parse(const std::string& text, const std::string& origin);

  ~ConfigNode();
  ConfigNode(const ConfigNode&);
  ConfigNode& operator=(const ConfigNode&);

  const std::string& file() const;
  /// Dotted key path of this node inside its file ("" for the top level).
  const std::string& path() const;

  bool has(const std::string& key) const;
  ConfigNode child(const std::string& key) const;
  /// A text that names a preset ("passing") or a file. A relative path (one with a '/' or
  /// ending in .yaml) is taken relative to the file this node came from, not the working
  /// directory, so that a config can be moved with the files it names.
  std::string reference(const std::string& key) const;
  std::string reference(const std::string& key, const std::string& fallback) const;
  /// A list of such references; an absent key is an empty list.
  std::vector<std::string> references(const std::string& key) const;
  std::vector<std::string> one_or_more_references(const std::string& key) const;
  /// Elements of a list-valued key (each element a map); an absent key is an empty list.
  std::vector<ConfigNode> children(const std::string& key) const;

  double number(const std::string& key, double lo, double hi) const;
  double number(const std::string& key, double lo, double hi, double fallback) const;
  std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi) const;
  std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi, std::int64_t fallback) const;
  bool boolean(const std::string& key) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  /// A text that must be one of `allowed`.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed) const;
  std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                     const std::string& fallback) const;
  /// A fixed-length list of numbers, each within [lo, hi].
  std::vector<double> numbers(const std::string& key, std::size_t count, double lo, double hi) const;
  /// A list of rows, each a list of `columns` numbers within [lo, hi]; absent is empty.
  std::vector<std::vector<double>> number_rows(const std::string& key, std::size_t columns, double lo, double hi) const;
  /// A list of texts; an absent key is an empty list.
  /// One text or a list of texts (required, not empty).
  std::vector<std::string> one_or_more_texts(const std::string& key) const;
  std::vector<std::string> texts(const std::string& key) const;
  std::vector<std::int64_t> integers(const std::string& key, std::int64_t lo, std::int64_t hi) const;
  /// A number `v` (the interval [v, v]) or a pair `[lo, hi]` with lo <= hi, within [min, max].
  Interval interval(const std::string& key, double min, double max) const;
  Interval interval(const std::string& key, double min, double max, Interval fallback) const;

  /// Throws naming the first key of this map that no accessor has read: catches typos.
  void reject_unknown_keys() const;
  /// Throws an error about `key` of this node with the given reason.
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;

 private:
  struct Impl;
  explicit ConfigNode(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Whether `name_or_path` is a path to a file rather than the name of a preset.
bool is_file_reference(const std::string& name_or_path);

/// Every file that the YAML file at `path` names by path, and every file those name in
/// turn, in first-seen order (relative paths taken as ConfigNode::reference does). A
/// fingerprint of a config must cover them: a changed scenario file changes the result.
std::vector<std::string> referenced_files(const std::string& path);

/// YAML text with its top-level `base: FILE` resolved, for a variant of a recipe that
/// states only what it changes: FILE's settings (its own base resolved first) with this
/// text's other keys laid over them, maps merged key by key, every other value (numbers,
/// texts, lists) replaced. FILE is taken relative to `origin`'s folder. The result is the
/// whole config as YAML, what a run then records; text without `base` comes back as it
/// is. Throws socnav::Error naming `origin` for a base that does not load, is not a map,
/// or leads back to itself.
std::string resolve_base(const std::string& text, const std::string& origin);

/// Where two YAML documents hold different data: comments, key order and number
/// formatting (1 vs 1.0) do not count. `key` is the dotted path ("" for the whole
/// document), `first`/`second` the values there ("(absent)" when missing).
struct YamlDifference {
  bool differs = false;
  std::string key, first, second;
};
/// `ignored` top-level keys do not count (e.g. a thread count that changes no result).
YamlDifference yaml_difference(const std::string& first, const std::string& second,
                               const std::vector<std::string>& ignored = {});

/// The resume check of a training run: throws unless the `given` config holds the data of
/// the `stored` one (the config the run in `checkpoint` was made with) but for the keys
/// that `may_change` (top level), naming the first difference.
void require_resumable_config(const std::string& checkpoint, const std::string& stored, const std::string& given,
                              const std::vector<std::string>& may_change);

}  // namespace socnav
