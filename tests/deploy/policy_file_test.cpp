// policy.socnav: what export writes, exact round trip of the policy's decisions, and one
// clear line for every file a robot must not run.

#include "socnav/deploy/policy_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "error_of.h"
#include "socnav/core/io.h"
#include "socnav/core/sectioned_file.h"
#include "socnav/learn/checkpoint.h"
#include "test_policy.h"

namespace socnav::deploy {
namespace {

namespace fs = std::filesystem;
using socnav::testing::error_of;
using testing::export_request;
using testing::make_checkpoint;
using testing::temp_path;

TEST(PolicyFile, RoundTripRecordsEverythingAndDecidesAsTheCheckpoint) {
  const std::string ckpt = make_checkpoint("roundtrip", 5);
  const std::string out = temp_path("roundtrip.socnav");
  fs::remove(out);
  ExportRequest r = export_request(ckpt, out);
  r.crop.width_px = 480;
  r.crop.height_px = 300;
  r.crop.x_px = 10;
  export_policy(r);
  EXPECT_FALSE(fs::exists(out + ".tmp"));
  for (const auto& entry : fs::directory_iterator(fs::path(out).parent_path())) {
    EXPECT_EQ(entry.path().string().find(out + "."), std::string::npos) << "left behind: " << entry.path();
  }

  DeployedPolicy policy = DeployedPolicy::load(out, {0.104});
  const PolicyInfo& info = policy.info();
  EXPECT_EQ(info.software, "socnav test");
  EXPECT_EQ(info.source_checkpoint, ckpt);
  EXPECT_EQ(info.trained_by, "bc");
  EXPECT_EQ(info.epoch, 3);
  EXPECT_EQ(info.platform.name, "turtlebot3_waffle");
  EXPECT_DOUBLE_EQ(info.platform.max_speed_mps, 0.26);
  EXPECT_DOUBLE_EQ(info.platform.max_turn_rate_rps, 1.82);
  EXPECT_DOUBLE_EQ(info.platform.camera.height_m, 0.104);
  EXPECT_DOUBLE_EQ(info.platform.camera.forward_offset_m, 0.064);
  EXPECT_EQ(info.model.width_px, 80);
  EXPECT_EQ(info.model.height_px, 50);
  EXPECT_DOUBLE_EQ(info.model.max_depth_m, 3.5);
  EXPECT_EQ(info.preprocessing.crop.width_px, 480);
  EXPECT_EQ(info.preprocessing.crop.height_px, 300);
  EXPECT_EQ(info.preprocessing.crop.x_px, 10);
  EXPECT_EQ(info.preprocessing.crop.y_px, -1);
  EXPECT_EQ(info.preprocessing.output_width_px, 80);
  EXPECT_DOUBLE_EQ(info.preprocessing.far_m, 3.5);
  EXPECT_DOUBLE_EQ(info.hfov_deg, 70.0);
  EXPECT_NE(info.normalisation.find("max_speed_mps"), std::string::npos);

  learn::Generator reference = learn::load_generator(ckpt);
  reference->eval();
  torch::manual_seed(9);
  for (int k = 0; k < 3; ++k) {
    const torch::Tensor depth = (torch::rand({1, 1, 50, 80}) * 3.5).contiguous();
    const std::array<float, 2> desired{0.6f, -0.8f};
    const std::array<float, 2> a = policy.act(depth.data_ptr<float>(), desired);
    torch::NoGradGuard no_grad;
    const torch::Tensor m = reference->forward(depth, torch::tensor({{0.6f, -0.8f}})).action_mean;
    EXPECT_EQ(a[0], m[0][0].item<float>());
    EXPECT_EQ(a[1], m[0][1].item<float>());
  }
}

TEST(PolicyFile, ForeignVersionedTruncatedCorruptAndMismatchedFilesGiveOneLine) {
  const std::string out = temp_path("errors.socnav");
  export_policy(export_request(make_checkpoint("errors"), out, "sim_agent"));
  const std::string good = read_file(out);
  const std::string bad = temp_path("bad.socnav");
  const auto load_bytes = [&](const std::string& bytes) {
    write_file_atomically(bad, bytes);
    return error_of([&] { DeployedPolicy::load(bad); });
  };

  EXPECT_EQ(error_of([&] { DeployedPolicy::load(temp_path("absent.socnav")); }),
            temp_path("absent.socnav") + ": no such file (policy file)");
  EXPECT_EQ(load_bytes("PK\x03\x04 a zip archive"), bad + ": not a socnav policy file (socnav export writes them)");
  std::string v2 = good;
  v2.replace(v2.find("format_version 1"), 16, "format_version 2");
  EXPECT_EQ(load_bytes(v2),
            bad + ": policy file format version 2, this socnav reads version 1 (export it again with this socnav)");
  // cut anywhere: in the header, the metadata, the weights, the checksum
  for (const std::size_t keep : {std::size_t(20), std::size_t(200), good.size() / 2, good.size() - 30, good.size() - 1}) {
    const std::string e = load_bytes(good.substr(0, keep));
    EXPECT_NE(e.find(bad + ": policy file is truncated"), std::string::npos) << keep << ": " << e;
  }
  // one byte changed in the middle of the weights
  std::string flipped = good;
  flipped[good.size() / 2] = char(flipped[good.size() / 2] ^ 0x10);
  EXPECT_NE(load_bytes(flipped).find(bad + ": policy file is corrupt (checksum "), std::string::npos);
  EXPECT_NE(load_bytes(good + "x").find(bad + ": policy file is corrupt"), std::string::npos);

  EXPECT_EQ(error_of([&] { DeployedPolicy::load(out, {0.104}); }),
            out + ": policy was trained for a camera 1.000 m above the floor (platform sim_agent), but this robot's is "
                  "0.104 m; train and export for this robot's platform");
  EXPECT_EQ(error_of([&] { DeployedPolicy::load(out, {1.005}); }), "");
}

// a file whose checksum is right but whose content no robot can use: every loader
// (evaluate, the navigator, Python) reads it through DeployedPolicy::load and refuses it
TEST(PolicyFile, ValidChecksumButNearBeyondFarOrDoubleWeightsIsRefused) {
  const std::string out = temp_path("valid_but_wrong.socnav");
  export_policy(export_request(make_checkpoint("valid_but_wrong"), out, "sim_agent"));
  const SectionedFileKind kind{"socnav-policy", kPolicyFormatVersion, {"meta", "weights"}, "policy file", "", ""};
  const std::vector<std::string> sections = read_sectioned_file(read_file(out), kind, out);
  std::string meta = sections[0];
  meta.replace(meta.find("near_m: "), meta.find('\n', meta.find("near_m: ")) - meta.find("near_m: "), "near_m: 9");
  const std::string bad = temp_path("near_beyond_far.socnav");
  write_file_atomically(bad, sectioned_file("socnav-policy", kPolicyFormatVersion, {{"meta", meta}, {"weights", sections[1]}}));
  EXPECT_NE(error_of([&] { DeployedPolicy::load(bad); }).find("near_m must be at least 0 and below far_m"),
            std::string::npos);

  learn::Generator wide = learn::load_generator(make_checkpoint("valid_but_wrong"));
  wide->to(torch::kDouble);
  std::ostringstream weights;
  torch::serialize::OutputArchive archive;
  wide->save(archive);
  archive.save_to(weights);
  write_file_atomically(bad, sectioned_file("socnav-policy", kPolicyFormatVersion, {{"meta", sections[0]}, {"weights", weights.str()}}));
  EXPECT_NE(error_of([&] { DeployedPolicy::load(bad); }).find("is Double, not Float"), std::string::npos);
}

TEST(PolicyFile, ExportRefusesBadInputBeforeWriting) {
  const std::string out = temp_path("refused.socnav");
  fs::remove(out);
  EXPECT_EQ(error_of([&] { export_policy(export_request(temp_path("none.pt"), out)); }),
            temp_path("none.pt") + ": no such file (checkpoint)");
  ExportRequest small = export_request(make_checkpoint("small"), out);
  small.crop.width_px = 60;
  EXPECT_EQ(error_of([&] { export_policy(small); }),
            "depth preprocessing: the crop (60 x 250) is smaller than the network's input (80 x 50)");
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace socnav::deploy
