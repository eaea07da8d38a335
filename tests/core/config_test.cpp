#include "socnav/core/config.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "error_of.h"
#include "socnav/core/error.h"
#include "socnav/core/io.h"

namespace socnav {
namespace {

using socnav::testing::error_of;

TEST(Config, OutOfRangeNamesFileKeyAndRange) {
  const ConfigNode root = ConfigNode::parse("dynamics:\n  k_soc: -1\n", "sim.yaml");
  const std::string msg = error_of([&] { root.child("dynamics").number("k_soc", 0.0, 1000.0); });
  EXPECT_EQ(msg, "sim.yaml: dynamics.k_soc = -1 is outside the allowed range [0, 1000]");
}

TEST(Config, MissingKeyAndWrongTypeAreNamed) {
  const ConfigNode root = ConfigNode::parse("a: hello\n", "x.yaml");
  EXPECT_EQ(error_of([&] { root.number("b", 0, 1); }), "x.yaml: b is missing");
  EXPECT_EQ(error_of([&] { root.number("a", 0, 1); }), "x.yaml: a = 'hello' is not a number");
}

TEST(Config, AValueWithANulIsNamedWholeInTheError) {
  // YAML's "\0" puts a NUL inside the value; what() is a C string and would end there
  const ConfigNode root = ConfigNode::parse("iterations: \"1\\0x\"\n", "gail.yaml");
  EXPECT_EQ(error_of([&] { root.integer("iterations", 1, 10); }),
            "gail.yaml: iterations = '1\\x00x' is not an integer");
  EXPECT_EQ(std::string(Error(std::string("a\0b\x1b[31m\nc\td", 12)).what()), "a\\x00b\\x1b[31m\nc\td");
}

TEST(Config, UnknownKeyIsRejectedAsTypo) {
  const ConfigNode root = ConfigNode::parse("k_soc: 1\nk_sco: 2\n", "x.yaml");
  root.number("k_soc", 0, 10);
  EXPECT_EQ(error_of([&] { root.reject_unknown_keys(); }),
            "x.yaml: k_sco is not a known key here (did you mean k_soc?)");
}

TEST(Config, ATypoIsNamedRatherThanTheKeyItHides) {
  const ConfigNode root = ConfigNode::parse("dynamics:\n  k_socc: 12\n  k_des: 2\n", "sim.yaml");
  const ConfigNode d = root.child("dynamics");
  EXPECT_EQ(error_of([&] { d.number("k_soc", 0, 100); }),
            "sim.yaml: dynamics.k_socc is not a known key here (did you mean k_soc?)");
  // an unrelated unknown key does not hide a missing one, and short keys are not guessed at
  const ConfigNode other = ConfigNode::parse("colour: red\ny: 1\n", "x.yaml");
  EXPECT_EQ(error_of([&] { other.number("k_soc", 0, 100); }), "x.yaml: k_soc is missing");
  EXPECT_EQ(error_of([&] { other.number("x", 0, 100); }), "x.yaml: x is missing");
  const ConfigNode far = ConfigNode::parse("k_soc: 1\nbanana: 2\n", "x.yaml");
  far.number("k_soc", 0, 10);
  EXPECT_EQ(error_of([&] { far.reject_unknown_keys(); }), "x.yaml: banana is not a known key here (a typo?)");
}

TEST(Config, AKeyWithoutItsUnitIsNamedWithTheUnit) {
  const ConfigNode platform = ConfigNode::parse("name: mybot\nmax_speed: 0.5\n", "mybot.yaml");
  EXPECT_EQ(error_of([&] { platform.number("max_speed_mps", 0.01, 10.0); }),
            "mybot.yaml: max_speed is not a known key here (did you mean max_speed_mps?)");
  // only the unit: a shorter stem of another key is not taken for it
  const ConfigNode stem = ConfigNode::parse("max: 0.5\n", "x.yaml");
  EXPECT_EQ(error_of([&] { stem.number("max_speed_mps", 0.01, 10.0); }), "x.yaml: max_speed_mps is missing");
}

TEST(Config, ADuplicatedKeyIsRejectedWithBothLines) {
  EXPECT_EQ(error_of([] { ConfigNode::parse("a: 1\nb: 2\na: 3\n", "x.yaml"); }),
            "x.yaml: a appears twice (lines 1 and 3)");
  EXPECT_EQ(error_of([] { ConfigNode::parse("m:\n  k: 1\n  k: 2\n", "x.yaml"); }),
            "x.yaml: m.k appears twice (lines 2 and 3)");
  EXPECT_EQ(error_of([] { ConfigNode::parse("l:\n  - {v: 1, v: 2}\n", "x.yaml"); }),
            "x.yaml: l[0].v appears twice (lines 2 and 2)");
}

TEST(Config, AFolderGivenAsAConfigFileIsNamed) {
  EXPECT_EQ(error_of([] { ConfigNode::load_file("/tmp"); }), "/tmp: is a folder, not a file");
}

TEST(Config, YamlDifferenceIgnoresCommentsOrderAndNumberFormat) {
  EXPECT_FALSE(yaml_difference("# one\na: 1\nb: [2, 3]\n", "b: [2, 3.0]  # two\na: 1.0\n").differs);
  const YamlDifference d = yaml_difference("seed: 2018\nm: {k: 1}\n", "# changed\nseed: 7\nm: {k: 1}\n");
  EXPECT_TRUE(d.differs);
  EXPECT_EQ(d.key, "seed");
  EXPECT_EQ(d.first, "2018");
  EXPECT_EQ(d.second, "7");
  const YamlDifference nested = yaml_difference("m: {k: 1}\n", "m: {k: 1, j: 2}\n");
  EXPECT_EQ(nested.key, "m.j");
  EXPECT_EQ(nested.first, "(absent)");
}

TEST(Config, MalformedYamlGivesLine) {
  const std::string msg = error_of([] { ConfigNode::parse("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_NE(msg.find("bad.yaml: malformed YAML at line"), std::string::npos) << msg;
}

/// Nine levels of ten aliases each: 10^9 nodes once expanded, in a few hundred bytes.
std::string alias_bomb(int levels) {
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int k = 1; k <= levels; ++k) {
    const std::string p = "*l" + std::to_string(k - 1);
    text += "l" + std::to_string(k) + ": &l" + std::to_string(k) + " [" + p;
    for (int i = 1; i < 10; ++i) text += ", " + p;
    text += "]\n";
  }
  return text;
}

// an alias bomb hung every loader (18 s at 7 levels, ten times more per level): one line,
// at once, whatever the depth; and a config's handful of aliases still reads
TEST(Config, AliasBombsDeepNestingHugeTextsAndComplexKeysAreOneLine) {
  for (const int levels : {4, 9}) {
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(error_of([&] { ConfigNode::parse(alias_bomb(levels), "bomb.yaml"); }),
              "bomb.yaml: more than 100000 YAML nodes with its aliases expanded (aliases of aliases?)");
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  }
  const ConfigNode ok = ConfigNode::parse("a: &v {x: 1}\nb: *v\n", "ok.yaml");
  EXPECT_EQ(ok.child("b").number("x", 0, 2), 1.0);
  EXPECT_NE(error_of([&] { ConfigNode::parse(std::string(100000, '[') + std::string(100000, ']'), "deep.yaml"); })
                .find("deep.yaml: malformed YAML"),
            std::string::npos);
  EXPECT_EQ(error_of([&] { ConfigNode::parse("a: " + std::string(2 << 20, 'x') + "\n", "huge.yaml"); }),
            "huge.yaml: 2097156 bytes of YAML, more than the 1 MiB a config may have");
  EXPECT_EQ(error_of([&] { ConfigNode::parse("? [a, b]\n: 1\n", "complex.yaml"); }),
            "complex.yaml: the top level has a key that is not a name (a list, line 1)");
  EXPECT_EQ(error_of([&] { ConfigNode::parse("sim:\n  ? {a: 1}\n  : 1\n", "complex.yaml"); }),
            "complex.yaml: sim has a key that is not a name (a map, line 2)");
}

TEST(Config, MissingFileIsNamed) {
  EXPECT_EQ(error_of([] { ConfigNode::load_file("/nonexistent/x.yaml"); }),
            "/nonexistent/x.yaml: no such file");
}

// A scenario in <dir>/scenarios names its platform as ../plat/mybot.yaml: that is
// an ablation states only what it changes: its base with its keys laid over, maps merged
TEST(Config, ABaseIsTheConfigItNamesWithTheOtherKeysLaidOver) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("socnav_config_base_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "variants");
  write_file_atomically((dir / "recipe.yaml").string(),
                        "seed: 1\ncost: {critic_weight: 1.0, time: 2.0}\nlist: [1, 2, 3]\n");
  const std::string variant = (dir / "variants" / "no_critic.yaml").string();
  const std::string text = "base: ../recipe.yaml\ncost: {critic_weight: 0.0}\nlist: [4]\n";
  write_file_atomically(variant, text);
  const ConfigNode n = ConfigNode::parse(resolve_base(text, variant), variant);
  EXPECT_EQ(n.integer("seed", 0, 10), 1) << "from the base";
  EXPECT_EQ(n.child("cost").number("critic_weight", 0, 10), 0.0) << "the variant's own";
  EXPECT_EQ(n.child("cost").number("time", 0, 10), 2.0) << "the map merged key by key";
  EXPECT_EQ(n.integers("list", 0, 10), std::vector<std::int64_t>{4}) << "a list replaced whole";
  EXPECT_FALSE(n.has("base"));
  // and the fingerprint of a pipeline stage follows the base: editing it reruns the variant
  EXPECT_EQ(referenced_files(variant), std::vector<std::string>{(dir / "recipe.yaml").string()});
  // a text without base comes back as it is; a missing base and a loop are one line each
  EXPECT_EQ(resolve_base("seed: 1 # kept\n", variant), "seed: 1 # kept\n");
  EXPECT_NE(error_of([&] { resolve_base("base: ../none.yaml\n", variant); }).find("base ../none.yaml is no file"),
            std::string::npos);
  write_file_atomically((dir / "a.yaml").string(), "base: b.yaml\n");
  write_file_atomically((dir / "b.yaml").string(), "base: a.yaml\n");
  EXPECT_NE(error_of([&] { resolve_base(read_file((dir / "a.yaml").string()), (dir / "a.yaml").string()); })
                .find("leads back to itself"),
            std::string::npos);
  fs::remove_all(dir);
}

// <dir>/plat/mybot.yaml wherever the command runs, and the fingerprint follows the chain.
TEST(Config, RelativePathsAreTakenFromTheFileThatNamesThem) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("socnav_config_refs_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "scenarios");
  fs::create_directories(dir / "plat");
  const std::string scenario = (dir / "scenarios" / "mine.yaml").string();
  const std::string platform = (dir / "plat" / "mybot.yaml").string();
  const std::string camera = (dir / "plat" / "camera.yaml").string();
  write_file_atomically(scenario, "robot:\n  platform: ../plat/mybot.yaml\nsim: paper\nnote: walls and/or doors\n");
  write_file_atomically(platform, "name: mybot\nsensors: [camera.yaml, " + scenario + "]\n");
  write_file_atomically(camera, "height_m: 0.4\n");

  const ConfigNode n = ConfigNode::load_file(scenario);
  EXPECT_EQ(n.child("robot").reference("platform"), platform);
  EXPECT_EQ(n.reference("sim"), "paper");  // a preset name stays a name
  EXPECT_EQ(n.reference("absent", "sim_agent"), "sim_agent");
  // text given in a test or built in has no folder: its paths stay as written
  EXPECT_EQ(ConfigNode::parse("p: ../plat/mybot.yaml\n", "built in").reference("p"), "../plat/mybot.yaml");
  // every file reached, once each (the platform names the scenario back), texts that name no file left out
  EXPECT_EQ(referenced_files(scenario), (std::vector<std::string>{platform, camera}));
  fs::remove_all(dir);
}

TEST(Config, IntervalTakesScalarOrOrderedPair) {
  const ConfigNode root = ConfigNode::parse("a: 2.5\nb: [1, 3]\nc: [3, 1]\n", "x.yaml");
  EXPECT_DOUBLE_EQ(root.interval("a", 0, 10).lo, 2.5);
  EXPECT_DOUBLE_EQ(root.interval("a", 0, 10).hi, 2.5);
  EXPECT_DOUBLE_EQ(root.interval("b", 0, 10).lo, 1.0);
  EXPECT_DOUBLE_EQ(root.interval("b", 0, 10).hi, 3.0);
  EXPECT_EQ(error_of([&] { root.interval("c", 0, 10); }), "x.yaml: c = [3, 1] has lo > hi");
}

TEST(Config, NestedListsNameTheirIndex) {
  const ConfigNode root = ConfigNode::parse("items:\n  - {v: 1}\n  - {v: 7}\nrows: [[1, 2], [3]]\n", "x.yaml");
  const auto items = root.children("items");
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(error_of([&] { items[1].number("v", 0, 5); }),
            "x.yaml: items[1].v = 7 is outside the allowed range [0, 5]");
  EXPECT_EQ(error_of([&] { root.number_rows("rows", 2, 0, 10); }), "x.yaml: rows[1] must be a list of 2 numbers");
}

TEST(Config, ChoiceListsTheAllowedValues) {
  const ConfigNode root = ConfigNode::parse("on_collision: stop\n", "x.yaml");
  EXPECT_EQ(error_of([&] {
              root.choice("on_collision", {"end", "count"});
            }),
            "x.yaml: on_collision = 'stop' is not one of: end, count");
}

}  // namespace
}  // namespace socnav
