#include "socnav/data/dataset.h"

#include <H5Cpp.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstring>
#include <limits>
#include <optional>
#include <filesystem>
#include <fstream>
#include <functional>

#include "socnav/core/error.h"
#include "socnav/core/io.h"

namespace socnav::data {
namespace {

namespace fs = std::filesystem;

// small and not square, so a transposed image cannot pass
constexpr DatasetShape kShape{5, 7};
// pairs per episode (ids 0..4): 180 pairs, so episodes straddle the 16-pair image chunks
const std::vector<int> kEpisodeLengths{30, 45, 20, 50, 35};

/// Pair `k` (counted over the whole data set), every value an independent formula of k.
Sample make_sample(int k, int episode, int step) {
  Sample s;
  const int h = kShape.height, w = kShape.width;
  s.depth.resize(std::size_t(h * w));
  s.rgb.resize(std::size_t(3 * h * w));
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      s.depth[std::size_t(r * w + c)] = float(k + r * 0.01 + c * 0.0001);
      for (int ch = 0; ch < 3; ++ch)
        s.rgb[std::size_t(3 * (r * w + c) + ch)] = std::uint8_t((k + r + c + 50 * ch) % 256);
    }
  }
  // a unit vector, as the reader requires
  s.desired_force = {std::cos(0.1f * float(k)), std::sin(0.1f * float(k))};
  s.social_force = {float(k) + 0.25f, float(k) - 0.75f};
  s.action = {1.0f / float(k + 1), -2.0f / float(k + 1)};
  s.velocity = {0.001f * float(k), 0.002f * float(k)};
  s.position = {10.0f + float(k), -5.0f - float(k)};
  s.heading = 0.01f * float(k);
  s.scenario = k % 6;
  s.episode = episode;
  s.step = step;
  s.perspective = k % 3 == 0 ? Perspective::Pedestrian : Perspective::Robot;
  s.split = episode % 4 == 3 ? Split::Eval : Split::Train;
  return s;
}

std::vector<Sample> all_samples() {
  std::vector<Sample> samples;
  for (int e = 0; e < int(kEpisodeLengths.size()); ++e) {
    for (int step = 0; step < kEpisodeLengths[std::size_t(e)]; ++step) {
      samples.push_back(make_sample(int(samples.size()), e, step));
    }
  }
  return samples;
}

std::int64_t pairs_before(int episode) {
  std::int64_t n = 0;
  for (int e = 0; e < episode; ++e) n += kEpisodeLengths[std::size_t(e)];
  return n;
}

/// Appends the pairs of episodes [first, last) and ends each episode.
void write_episodes(DatasetWriter& w, const std::vector<Sample>& samples, int first, int last) {
  for (const Sample& s : samples) {
    if (s.episode < first || s.episode >= last) continue;
    w.append(s);
    if (s.step + 1 == kEpisodeLengths[std::size_t(s.episode)]) w.end_episode();
  }
}

Attributes provenance() {
  std::string config;
  // a long multi-line value (a whole YAML config is typical): more than HDF5's 64 KiB
  // limit for attributes stored in the object header
  for (int i = 0; i < 4000; ++i) config += "key_" + std::to_string(i) + ": " + std::to_string(i * 0.5) + "\n";
  return {{"seed", "42"}, {"config.yaml", config}, {"sim/version", "0.1.0"}, {"empty", ""}};
}

bool same_bytes(const void* a, const void* b, std::size_t n) { return std::memcmp(a, b, n) == 0; }

void expect_same(const Sample& got, const Sample& want, std::int64_t k) {
  SCOPED_TRACE("pair " + std::to_string(k));
  ASSERT_EQ(got.depth.size(), want.depth.size());
  ASSERT_EQ(got.rgb.size(), want.rgb.size());
  EXPECT_TRUE(same_bytes(got.depth.data(), want.depth.data(), 4 * want.depth.size()));
  EXPECT_TRUE(same_bytes(got.rgb.data(), want.rgb.data(), want.rgb.size()));
  EXPECT_TRUE(same_bytes(got.desired_force.data(), want.desired_force.data(), 8));
  EXPECT_TRUE(same_bytes(got.social_force.data(), want.social_force.data(), 8));
  EXPECT_TRUE(same_bytes(got.action.data(), want.action.data(), 8));
  EXPECT_TRUE(same_bytes(got.velocity.data(), want.velocity.data(), 8));
  EXPECT_TRUE(same_bytes(got.position.data(), want.position.data(), 8));
  EXPECT_TRUE(same_bytes(&got.heading, &want.heading, 4));
  EXPECT_EQ(got.scenario, want.scenario);
  EXPECT_EQ(got.episode, want.episode);
  EXPECT_EQ(got.step, want.step);
  EXPECT_EQ(got.perspective, want.perspective);
  EXPECT_EQ(got.split, want.split);
}

void expect_columns(const DatasetReader::Columns& got, const std::vector<Sample>& want) {
  ASSERT_EQ(got.heading.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    SCOPED_TRACE("pair " + std::to_string(k));
    const Sample& s = want[k];
    EXPECT_TRUE(same_bytes(got.desired_force[k].data(), s.desired_force.data(), 8));
    EXPECT_TRUE(same_bytes(got.social_force[k].data(), s.social_force.data(), 8));
    EXPECT_TRUE(same_bytes(got.action[k].data(), s.action.data(), 8));
    EXPECT_TRUE(same_bytes(got.velocity[k].data(), s.velocity.data(), 8));
    EXPECT_TRUE(same_bytes(got.position[k].data(), s.position.data(), 8));
    EXPECT_TRUE(same_bytes(&got.heading[k], &s.heading, 4));
    EXPECT_EQ(got.scenario[k], s.scenario);
    EXPECT_EQ(got.episode[k], s.episode);
    EXPECT_EQ(got.step[k], s.step);
    EXPECT_EQ(got.perspective[k], std::int32_t(s.perspective));
    EXPECT_EQ(got.split[k], std::int32_t(s.split));
  }
}

/// Everything in `path`, compared pair by pair with `want`.
void expect_file_holds(const std::string& path, const std::vector<Sample>& want) {
  const DatasetReader reader(path);
  ASSERT_EQ(reader.size(), std::int64_t(want.size()));
  std::vector<Sample> got;
  reader.read_range(0, reader.size(), got);
  for (std::size_t k = 0; k < want.size(); ++k) expect_same(got[k], want[k], std::int64_t(k));
  expect_columns(reader.columns(), want);
}

/// The message of the socnav::Error that `f` throws, or "(no error)".
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

#define EXPECT_ERROR(statement, fragment)                              \
  do {                                                                 \
    const std::string message_ = error_of([&] { statement; });         \
    EXPECT_NE(message_.find(fragment), std::string::npos) << message_; \
  } while (false)

void open_reader(const std::string& path) { const DatasetReader reader(path); }

void read_everything(const std::string& path) {
  const DatasetReader reader(path);
  Sample s;
  for (std::int64_t k = 0; k < reader.size(); ++k) reader.read(k, s);
  reader.columns();
}

class DatasetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() / ("socnav_data_test_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  /// A finished data set of every episode of `samples`.
  std::string write_reference(const std::string& name) {
    const std::string path = file(name);
    DatasetWriter w(path, kShape, provenance());
    write_episodes(w, samples_, 0, int(kEpisodeLengths.size()));
    w.finish({{"pairs", "180"}});
    return path;
  }

  fs::path dir_;
  const std::vector<Sample> samples_ = all_samples();
};

TEST_F(DatasetTest, RoundTripIsBitForBit) {
  const std::string path = file("sub/dir/set.h5");
  DatasetWriter w(path, kShape, provenance());
  for (int e = 0; e < int(kEpisodeLengths.size()); ++e) {
    write_episodes(w, samples_, e, e + 1);
    EXPECT_EQ(w.committed(), pairs_before(e + 1));
    EXPECT_EQ(int(w.completed_episodes().size()), e + 1);
  }
  EXPECT_EQ(w.completed_episodes(), (std::vector<std::int32_t>{0, 1, 2, 3, 4}));
  w.finish({{"pairs", "180"}, {"seed", "final value wins"}});

  const DatasetReader reader(path);
  EXPECT_EQ(reader.size(), 180);
  EXPECT_EQ(reader.shape().height, 5);
  EXPECT_EQ(reader.shape().width, 7);
  Attributes want = provenance();
  want["pairs"] = "180";
  want["seed"] = "final value wins";
  want["complete"] = "true";  // written by finish: the data set is whole
  EXPECT_EQ(reader.attributes(), want);

  // one pair, values by hand: pair 3, row 2, column 1
  Sample s;
  reader.read(3, s);
  EXPECT_FLOAT_EQ(s.depth[2 * 7 + 1], 3.0201f);
  EXPECT_EQ(s.rgb[3 * (2 * 7 + 1) + 1], 3 + 2 + 1 + 50);
  EXPECT_EQ(s.perspective, Perspective::Pedestrian);

  for (std::int64_t k = 0; k < reader.size(); ++k) {
    reader.read(k, s);  // reuses the buffers of `s`
    expect_same(s, samples_[std::size_t(k)], k);
  }
  std::vector<Sample> batch;
  for (const auto& [first, count] : {std::pair<int, int>{50, 100}, {0, 180}, {179, 1}, {63, 2}}) {
    reader.read_range(first, count, batch);
    ASSERT_EQ(int(batch.size()), count);
    for (int i = 0; i < count; ++i) expect_same(batch[std::size_t(i)], samples_[std::size_t(first + i)], first + i);
  }
  reader.read_range(10, 0, batch);
  EXPECT_TRUE(batch.empty());
  expect_columns(reader.columns(), samples_);
}

TEST_F(DatasetTest, SameAppendsGiveTheSameFile) {
  const std::string a = write_reference("a.h5");
  const std::string b = write_reference("b.h5");
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  const std::string bytes_a((std::istreambuf_iterator<char>(fa)), std::istreambuf_iterator<char>());
  const std::string bytes_b((std::istreambuf_iterator<char>(fb)), std::istreambuf_iterator<char>());
  EXPECT_FALSE(bytes_a.empty());
  EXPECT_TRUE(bytes_a == bytes_b);
}

TEST_F(DatasetTest, FinalFileAppearsOnlyAtFinish) {
  const std::string path = file("set.h5");
  DatasetWriter w(path, kShape, {});
  EXPECT_TRUE(fs::exists(path + ".partial"));
  write_episodes(w, samples_, 0, 2);
  EXPECT_FALSE(fs::exists(path));
  // pairs appended after the last end_episode are kept by finish
  for (std::size_t k = 75; k < 80; ++k) w.append(samples_[k]);
  w.finish();
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));
  EXPECT_EQ(w.committed(), 80);
  expect_file_holds(path, std::vector<Sample>(samples_.begin(), samples_.begin() + 80));
  EXPECT_ERROR(w.append(samples_[80]), "already finished");
}

TEST_F(DatasetTest, SecondWriterOfTheSamePathFailsAndSparesTheFirst) {
  const std::string path = file("set.h5");
  DatasetWriter first(path, kShape, {});
  write_episodes(first, samples_, 0, 1);
  EXPECT_ERROR(DatasetWriter(path, kShape, {}), "set.h5.partial: cannot create: ");
  write_episodes(first, samples_, 1, 2);
  first.finish();
  expect_file_holds(path, std::vector<Sample>(samples_.begin(), samples_.begin() + 75));
}

TEST_F(DatasetTest, EmptyDataSetIsValid) {
  const std::string path = file("empty.h5");
  DatasetWriter(path, kShape, {}).finish();
  const DatasetReader reader(path);
  EXPECT_EQ(reader.size(), 0);
  EXPECT_TRUE(reader.columns().episode.empty());
  Sample s;
  EXPECT_ERROR(reader.read(0, s), "outside the data set's [0, 0)");
}

TEST_F(DatasetTest, WriterRejectsBadShapesAndImages) {
  const std::string path = file("set.h5");
  EXPECT_ERROR(DatasetWriter(path, {0, 7}, {}), "must be positive");
  EXPECT_ERROR(DatasetWriter(path, {5, -1}, {}), "must be positive");
  EXPECT_ERROR(DatasetWriter(path, kShape, {{"", "x"}}), "attribute names must not be empty");
  DatasetWriter w(path, kShape, {});
  Sample wrong = samples_[0];
  wrong.depth.pop_back();
  EXPECT_ERROR(w.append(wrong), "34 depth values and 105 rgb bytes but 5 x 7 images need 35 and 105");
  wrong = samples_[0];
  wrong.rgb.resize(35);
  EXPECT_ERROR(w.append(wrong), "need 35 and 105");
  w.finish();
  EXPECT_EQ(DatasetReader(path).size(), 0);
}

// values a collection never writes: NaN depth, an action of 3e38 (its loss is inf and the
// training diverges), a scenario index of 1e8 (dataset info sized a table by it and hung):
// each refused on load, naming the pair and the column
TEST_F(DatasetTest, ReaderRejectsValuesNoCollectionWrites) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<std::pair<std::function<void(Sample&)>, std::string>> cases{
      {[&](Sample& s) { s.action[0] = 3e38f; }, "pair 57: action (3e+38, "},
      {[&](Sample& s) { s.desired_force[1] = nan; }, "pair 57: desired_force"},
      {[&](Sample& s) { s.velocity[0] = INFINITY; }, "pair 57: velocity"},
      {[&](Sample& s) { s.heading = nan; }, "pair 57: heading is not finite"},
      {[&](Sample& s) { s.scenario = 100000000; }, "pair 57: scenario 100000000 is not an index of its"},
      {[&](Sample& s) { s.split = Split(7); }, "pair 57: split 7 is not 0 (train) or 1 (eval)"},
      {[&](Sample& s) { s.episode = -3; }, "pair 57: episode -3 is not an episode number"},
  };
  for (std::size_t c = 0; c < cases.size(); ++c) {
    std::vector<Sample> samples = samples_;
    cases[c].first(samples[57]);
    const std::string path = file("bad_" + std::to_string(c) + ".h5");
    DatasetWriter w(path, kShape, provenance());
    // episodes end where the unchanged pairs' do (pair 57's episode may be the bad value)
    for (std::size_t i = 0; i < samples.size(); ++i) {
      w.append(samples[i]);
      if (samples_[i].step + 1 == kEpisodeLengths[std::size_t(samples_[i].episode)]) w.end_episode();
    }
    w.finish({});
    EXPECT_ERROR(open_reader(path), path + ": " + cases[c].second);
  }
  // depth: on reading the pair, beyond the camera's range of the file's sensor config
  std::vector<Sample> samples = samples_;
  samples[3].depth[5] = nan;
  const std::string path = file("bad_depth.h5");
  Attributes with_range = provenance();
  with_range["sensor_config"] = "camera: {far_m: 200.0}\n";
  DatasetWriter w(path, kShape, with_range);
  for (const Sample& s : samples) {
    w.append(s);
    if (s.step + 1 == kEpisodeLengths[std::size_t(s.episode)]) w.end_episode();
  }
  w.finish({});
  const DatasetReader reader(path);
  Sample got;
  reader.read(2, got);
  EXPECT_ERROR(reader.read(3, got), path + ": pair 3: depth pixel 5 = nan m is not finite or outside [0, 200]");
  std::vector<Sample> range;
  EXPECT_ERROR(reader.read_range(0, 10, range), "pair 3: depth pixel 5");
}

TEST_F(DatasetTest, ReaderRejectsMissingAndNonHdf5Files) {
  EXPECT_ERROR(open_reader(file("nothing.h5")), "nothing.h5: cannot open: no such file");
  fs::create_directories(dir_);
  std::ofstream(file("notes.h5")) << "these are not the pairs you are looking for\n";
  EXPECT_ERROR(open_reader(file("notes.h5")), "notes.h5: cannot open: not an HDF5 file");
  std::ofstream(file("zero.h5")).close();
  EXPECT_ERROR(open_reader(file("zero.h5")), "zero.h5: cannot open: not an HDF5 file");
  EXPECT_ERROR(open_reader(dir_.string()), "it is a folder");
}

TEST_F(DatasetTest, ReaderRejectsTruncatedFiles) {
  const std::string path = write_reference("set.h5");
  const auto size = fs::file_size(path);
  const std::string cut = file("cut.h5");
  for (double fraction : {0.5, 0.01, 0.25, 0.75, 0.99}) {
    fs::copy_file(path, cut, fs::copy_options::overwrite_existing);
    fs::resize_file(cut, std::uintmax_t(double(size) * fraction));
    const std::string message = error_of([&] { read_everything(cut); });
    EXPECT_NE(message.find("cut.h5: "), std::string::npos) << fraction << ": " << message;
    EXPECT_NE(message.find("truncated"), std::string::npos) << fraction << ": " << message;
  }
  fs::copy_file(path, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, size / 2);
  EXPECT_ERROR(read_everything(cut), "cut.h5: cannot open: truncated (" + std::to_string(size / 2) + " of " +
                                         std::to_string(size) + " bytes)");
}

TEST_F(DatasetTest, DamagedBytesGiveAnErrorNotACrash) {
  const std::string path = write_reference("set.h5");
  const std::string bytes = read_file(path);
  const std::string bad = file("bad.h5");
  // 16 bytes of 0xff at about 250 places, metadata and chunks alike (an odd step, so
  // every alignment occurs); each read must fail with our error or read the file whole.
  // (Not every damage is detected: HDF5 does not checksum chunk indexes or attribute
  // values over 64 KiB, such as this file's config.yaml.)
  int errors = 0;
  for (std::size_t at = 0; at < bytes.size(); at += bytes.size() / 250 | 1) {
    std::string damaged = bytes;
    for (std::size_t i = at; i < std::min(bytes.size(), at + 16); ++i) damaged[i] = '\xff';
    std::ofstream(bad, std::ios::binary | std::ios::trunc) << damaged;
    const std::string message = error_of([&] {
      const DatasetReader reader(bad);
      std::vector<Sample> all;
      reader.read_range(0, reader.size(), all);
      reader.columns();
    });
    if (message == "(no error)") continue;
    ++errors;
    EXPECT_EQ(message.rfind(bad + ": ", 0), 0u) << message;
  }
  EXPECT_GT(errors, 20);
}

TEST_F(DatasetTest, ReaderRejectsForeignHdf5Files) {
  fs::create_directories(dir_);
  {
    H5::H5File f(file("foreign.h5"), H5F_ACC_TRUNC);
    const hsize_t dims[1] = {4};
    f.createDataSet("depth", H5::PredType::NATIVE_FLOAT, H5::DataSpace(1, dims));
  }
  EXPECT_ERROR(open_reader(file("foreign.h5")), "foreign.h5: not a socnav data set (no 'format' attribute)");
  {
    H5::H5File f(file("foreign.h5"), H5F_ACC_RDWR);
    H5::StrType type(H5::PredType::C_S1, 5);  // a fixed-length string, as other tools write
    f.createAttribute("format", type, H5::DataSpace(H5S_SCALAR)).write(type, std::string("other"));
  }
  EXPECT_ERROR(open_reader(file("foreign.h5")), "not a socnav data set (format is 'other'");
}

/// Replaces dataset `name` of the data set at `path` with an empty one of `type` and `dims`.
void replace_dataset(const std::string& path, const std::string& name, const H5::PredType& type,
                     std::vector<hsize_t> dims) {
  H5::H5File f(path, H5F_ACC_RDWR);
  f.unlink(name);
  f.createDataSet(name, type, H5::DataSpace(int(dims.size()), dims.data()));
}

TEST_F(DatasetTest, ReaderRejectsWrongTypesAndShapes) {
  const std::string ref = write_reference("ref.h5");
  const std::string path = file("bad.h5");
  const auto fresh = [&] { fs::copy_file(ref, path, fs::copy_options::overwrite_existing); };

  fresh();
  replace_dataset(path, "depth", H5::PredType::IEEE_F64LE, {180, 5, 7});
  EXPECT_ERROR(open_reader(path), "bad.h5: dataset 'depth' has type float64 but float32 was expected");
  fresh();
  replace_dataset(path, "step", H5::PredType::STD_I64LE, {180});
  EXPECT_ERROR(open_reader(path), "dataset 'step' has type int64 but int32 was expected");
  fresh();
  replace_dataset(path, "rgb", H5::PredType::STD_I8LE, {180, 5, 7, 3});
  EXPECT_ERROR(open_reader(path), "dataset 'rgb' has type int8 but uint8 was expected");
  fresh();
  replace_dataset(path, "rgb", H5::PredType::STD_U8LE, {180, 5, 7});
  EXPECT_ERROR(open_reader(path), "bad.h5: dataset 'rgb' has shape (180, 5, 7) but (N, 5, 7, 3) was expected");
  fresh();
  replace_dataset(path, "depth", H5::PredType::IEEE_F32LE, {180, 7, 5});
  EXPECT_ERROR(open_reader(path), "dataset 'depth' has shape (180, 7, 5) but (N, 5, 7) was expected");
  fresh();
  replace_dataset(path, "heading", H5::PredType::IEEE_F32LE, {179});
  EXPECT_ERROR(open_reader(path), "dataset 'heading' has 179 pairs but 'depth' has 180");
  fresh();
  H5::H5File(path, H5F_ACC_RDWR).unlink("split");
  EXPECT_ERROR(open_reader(path), "bad.h5: missing dataset 'split'");
}

TEST_F(DatasetTest, ReaderRejectsOtherFormatVersions) {
  const std::string path = write_reference("set.h5");
  {
    H5::H5File f(path, H5F_ACC_RDWR);
    const int version = kFormatVersion + 1;
    f.openAttribute("format_version").write(H5::PredType::NATIVE_INT, &version);
  }
  EXPECT_ERROR(open_reader(path), "set.h5: format version 2, this socnav reads version 1");
}

TEST_F(DatasetTest, ReadingOutsideTheDataSetThrows) {
  const DatasetReader reader(write_reference("set.h5"));
  Sample s;
  std::vector<Sample> batch;
  EXPECT_ERROR(reader.read(180, s), "pairs [180, 181) are outside the data set's [0, 180)");
  EXPECT_ERROR(reader.read(-1, s), "outside");
  EXPECT_ERROR(reader.read_range(179, 2, batch), "pairs [179, 181) are outside");
  EXPECT_ERROR(reader.read_range(-1, 1, batch), "outside");
  EXPECT_ERROR(reader.read_range(0, -1, batch), "outside");
}

TEST_F(DatasetTest, ResumeContinuesAnInterruptedWriteBitForBit) {
  const std::string ref = write_reference("ref.h5");
  const std::string path = file("set.h5");
  {
    DatasetWriter w(path, kShape, provenance());
    write_episodes(w, samples_, 0, 3);
    // part of episode 3, then the writer goes away as in an interrupt
    for (std::int64_t k = pairs_before(3); k < pairs_before(3) + 10; ++k) w.append(samples_[std::size_t(k)]);
  }
  EXPECT_FALSE(fs::exists(path));
  ASSERT_TRUE(fs::exists(path + ".partial"));
  {
    DatasetWriter w = DatasetWriter::resume(path, kShape, provenance());
    EXPECT_EQ(w.committed(), 30 + 45 + 20);
    EXPECT_EQ(w.completed_episodes(), (std::vector<std::int32_t>{0, 1, 2}));
    write_episodes(w, samples_, 3, 4);
  }  // a second interrupt, between episodes
  DatasetWriter w = DatasetWriter::resume(path, kShape, provenance());
  EXPECT_EQ(w.committed(), pairs_before(4));
  EXPECT_EQ(w.completed_episodes(), (std::vector<std::int32_t>{0, 1, 2, 3}));
  write_episodes(w, samples_, 4, 5);
  EXPECT_FALSE(fs::exists(path));
  w.finish({{"pairs", "180"}});
  EXPECT_FALSE(fs::exists(path + ".partial"));

  expect_file_holds(path, samples_);
  const DatasetReader resumed(path), reference(ref);
  EXPECT_EQ(resumed.attributes(), reference.attributes());
}

TEST_F(DatasetTest, ResumeAfterTheWriterProcessIsKilled) {
  const std::string path = file("set.h5");
  // a child process writes three episodes and part of a fourth, then dies without a
  // chance to close anything
  EXPECT_EXIT(
      {
        DatasetWriter w(path, kShape, provenance());
        write_episodes(w, samples_, 0, 3);
        for (std::int64_t k = pairs_before(3); k < pairs_before(3) + 10; ++k) w.append(samples_[std::size_t(k)]);
        std::raise(SIGKILL);
      },
      ::testing::KilledBySignal(SIGKILL), "");
  EXPECT_FALSE(fs::exists(path));
  DatasetWriter w = DatasetWriter::resume(path, kShape, provenance());
  EXPECT_EQ(w.committed(), pairs_before(3));
  EXPECT_EQ(w.completed_episodes(), (std::vector<std::int32_t>{0, 1, 2}));
  write_episodes(w, samples_, 3, 5);
  w.finish();
  expect_file_holds(path, samples_);
}

TEST_F(DatasetTest, ResumeDropsRowsBeyondTheCommittedCount) {
  const std::string path = file("set.h5");
  {
    DatasetWriter w(path, kShape, provenance());
    write_episodes(w, samples_, 0, 2);
  }
  // what a crash inside end_episode leaves: longer datasets, the old committed count
  {
    H5::H5File f(path + ".partial", H5F_ACC_RDWR);
    for (const char* name : {"depth", "rgb", "action", "heading", "episode"}) {
      H5::DataSet ds = f.openDataSet(name);
      std::vector<hsize_t> dims(std::size_t(ds.getSpace().getSimpleExtentNdims()));
      ds.getSpace().getSimpleExtentDims(dims.data());
      dims[0] += 7;
      ds.extend(dims.data());
    }
  }
  EXPECT_ERROR(open_reader(path + ".partial"), "dataset 'desired_force' has 75 pairs but 'depth' has 82");
  {
    DatasetWriter w = DatasetWriter::resume(path, kShape, provenance());
    EXPECT_EQ(w.committed(), 75);
    EXPECT_EQ(w.completed_episodes(), (std::vector<std::int32_t>{0, 1}));
  }
  // the truncation is on disk at once, and finishing without more pairs keeps 75
  EXPECT_EQ(DatasetReader(path + ".partial").size(), 75);
  DatasetWriter::resume(path, kShape, provenance()).finish();
  expect_file_holds(path, std::vector<Sample>(samples_.begin(), samples_.begin() + 75));
}

TEST_F(DatasetTest, ResumeRejectsMismatchesClearly) {
  const std::string path = file("set.h5");
  EXPECT_ERROR(DatasetWriter::resume(path, kShape, {}), "set.h5.partial: cannot resume: no such file");
  {
    DatasetWriter w(path, kShape, provenance());
    write_episodes(w, samples_, 0, 1);
  }
  EXPECT_ERROR(DatasetWriter::resume(path, {6, 7}, provenance()),
               "set.h5.partial: cannot resume: the partial file has 5 x 7 images (height x width) but 6 x 7");
  Attributes other = provenance();
  other["seed"] = "43";
  EXPECT_ERROR(DatasetWriter::resume(path, kShape, other),
               "cannot resume: attribute 'seed' is '42' in the partial file but '43' was given");
  other = provenance();
  other["extra"] = "1";
  EXPECT_ERROR(DatasetWriter::resume(path, kShape, other), "attribute 'extra' was given but the partial file has none");
  other = provenance();
  other.erase("empty");
  EXPECT_ERROR(DatasetWriter::resume(path, kShape, other), "attribute 'empty' is in the partial file but not given");
  // failed attempts leave the partial file as it was
  EXPECT_EQ(DatasetWriter::resume(path, kShape, provenance()).committed(), 30);

  std::ofstream(path + ".journal") << "not a journal";
  EXPECT_ERROR(DatasetWriter::resume(path, kShape, {}), "set.h5.journal: cannot resume: not a socnav collection journal");
  fs::remove(path + ".journal");
  EXPECT_ERROR(DatasetWriter::resume(path, kShape, {}), "set.h5.journal: cannot resume: no journal");
  EXPECT_FALSE(fs::exists(path));
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST_F(DatasetTest, ResumeTrustsTheJournalNotADamagedPartialFile) {
  const std::string ref = write_reference("ref.h5");
  const std::string path = file("set.h5");
  {
    DatasetWriter w(path, kShape, provenance());
    write_episodes(w, samples_, 0, 3);
  }
  // what a kill inside an HDF5 append can leave: committed pairs holding other bytes
  std::ofstream(path + ".partial", std::ios::binary | std::ios::trunc) << "not hdf5 any more";
  DatasetWriter w = DatasetWriter::resume(path, kShape, provenance());
  EXPECT_EQ(w.completed_episodes(), (std::vector<std::int32_t>{0, 1, 2}));
  write_episodes(w, samples_, 3, 5);
  w.finish({{"pairs", "180"}});
  EXPECT_FALSE(fs::exists(path + ".journal"));
  expect_file_holds(path, samples_);
  EXPECT_EQ(bytes_of(path), bytes_of(ref));
}

TEST_F(DatasetTest, ResumeCutsATornJournalRecordAndEveryRecordAfterADamagedOne) {
  const std::string path = file("set.h5");
  const auto three_episodes = [&] {
    DatasetWriter w(path, kShape, provenance());
    write_episodes(w, samples_, 0, 3);
  };
  three_episodes();
  const std::string journal = bytes_of(path + ".journal");
  // torn: the last record lost its last 100 bytes
  fs::resize_file(path + ".journal", journal.size() - 100);
  EXPECT_EQ(DatasetWriter::resume(path, kShape, provenance()).completed_episodes(),
            (std::vector<std::int32_t>{0, 1}));
  EXPECT_EQ(DatasetReader(path + ".partial").size(), pairs_before(2));
  // damaged: one byte of the second record's pairs flipped; the third is whole but follows it
  three_episodes();
  {
    std::string damaged = journal;
    const std::size_t second = journal.find("EPIS", journal.find("EPIS") + 4);
    ASSERT_NE(second, std::string::npos);
    damaged[second + 40] = char(damaged[second + 40] ^ 0x10);
    std::ofstream(path + ".journal", std::ios::binary | std::ios::trunc) << damaged;
  }
  DatasetWriter w = DatasetWriter::resume(path, kShape, provenance());
  EXPECT_EQ(w.completed_episodes(), (std::vector<std::int32_t>{0}));
  write_episodes(w, samples_, 1, 5);
  w.finish();
  expect_file_holds(path, samples_);
}

// The fault-injection hook ends the writer's process after its N-th write or sync, for
// every N of a whole write: each cut, resumed, gives the uninterrupted file byte for byte.
TEST_F(DatasetTest, AKillAfterAnyWriteOrSyncResumesToTheUninterruptedFile) {
  const std::string ref = write_reference("ref.h5");
  const std::string reference = bytes_of(ref);
  const std::string path = file("set.h5");
  int resumed = 0;
  for (int n = 1; n <= 60; ++n) {
    SCOPED_TRACE("killed after write or sync " + std::to_string(n));
    for (const char* suffix : {"", ".partial", ".journal"}) fs::remove(path + suffix);
    EXPECT_EXIT(
        {
          setenv("SOCNAV_FAULT_AFTER_WRITES", std::to_string(n).c_str(), 1);
          DatasetWriter w(path, kShape, provenance());
          write_episodes(w, samples_, 0, 5);
          w.finish({{"pairs", "180"}});
          _exit(0);
        },
        [](int status) { return WIFEXITED(status) && (WEXITSTATUS(status) == 137 || WEXITSTATUS(status) == 0); },
        "");
    if (!fs::exists(path)) {
      // before the partial file existed there is nothing to resume: collect starts over
      std::optional<DatasetWriter> w;
      if (fs::exists(path + ".partial")) {
        w.emplace(DatasetWriter::resume(path, kShape, provenance()));
        ++resumed;
      } else {
        w.emplace(path, kShape, provenance());
      }
      std::vector<std::int32_t> done = w->completed_episodes();
      write_episodes(*w, samples_, done.empty() ? 0 : done.back() + 1, 5);
      w->finish({{"pairs", "180"}});
    }
    EXPECT_EQ(bytes_of(path), reference);
    EXPECT_FALSE(fs::exists(path + ".journal"));
  }
  // every write and sync of the 5 episodes was a cut point (the rest finished first)
  EXPECT_GE(resumed, 5 * 7);
}

}  // namespace
}  // namespace socnav::data
