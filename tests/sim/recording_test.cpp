#include "socnav/sim/recording.h"

#include <gtest/gtest.h>

#include <sstream>

#include "sim/small_recording.h"
#include "error_of.h"

namespace socnav::sim {
namespace {

using socnav::testing::error_of;

Recording parse(const std::string& text) {
  std::istringstream in(text);
  return parse_recording(in, "small.txt");
}

TEST(Recording, DerivesTheFrameStepFromThePeoplesGaps) {
  const Recording r = testing::small_recording();
  // person 1's gaps 10, 20, 10; person 2's 10, 10, 10: 10 is the most common
  EXPECT_EQ(r.frame_step, 10);
  EXPECT_EQ(r.frames, (std::vector<long>{0, 10, 20, 30, 40}));
  EXPECT_EQ(r.people_per_frame, (std::vector<int>{2, 2, 1, 2, 1}));
  EXPECT_DOUBLE_EQ(r.duration_s(), 4 * kFramePeriodS);
}

TEST(Recording, KeepsASkippedFrameOutOfTheTrackAndItsSpeedRight) {
  const Recording r = testing::small_recording();
  ASSERT_EQ(r.pedestrians.size(), 2u);
  const RecordedPerson& p = r.pedestrians[0];
  EXPECT_EQ(p.id, 1);
  ASSERT_EQ(p.track.size(), 4u);
  EXPECT_DOUBLE_EQ(p.track[2].t_s, 1.2);  // frame 30, after the missing 20
  EXPECT_DOUBLE_EQ(p.start_s(), 0);
  EXPECT_DOUBLE_EQ(p.end_s(), 1.6);
  EXPECT_DOUBLE_EQ(p.path_m, 2.0);
  // 0.5 m in 0.4 s, 1.0 m in 0.8 s, 0.5 m in 0.4 s: all 1.25 m/s
  EXPECT_NEAR(p.preferred_speed_mps, 1.25, 1e-12);
}

TEST(Recording, PreferredSpeedIsTheMedianOverTheTrack) {
  const RecordedPerson& p = testing::small_recording().pedestrians[1];
  // 1 m/s, 1 m/s, 2 m/s: the median is 1 m/s, the mean would be 1.33
  EXPECT_NEAR(p.preferred_speed_mps, 1.0, 1e-12);
  EXPECT_NEAR(p.path_m, 1.6, 1e-12);
}

TEST(Recording, ReadsWindowsLineEndings) {
  const Recording r = parse("0 1 0 0\r\n10 1 0.5 0\r\n");
  EXPECT_EQ(r.frame_step, 10);
  EXPECT_NEAR(r.pedestrians[0].preferred_speed_mps, 1.25, 1e-12);
}

TEST(Recording, MalformedRowsNameTheFileAndLine) {
  EXPECT_EQ(error_of([] { parse("0 1 0 0\n10 1 zero 0\n"); }), "small.txt:2: x 'zero' is not a number");
  EXPECT_EQ(error_of([] { parse("0 1 0 0\n10 1 0\n"); }),
            "small.txt:2: expected at least 4 columns (frame id x y), found 3");
  EXPECT_EQ(error_of([] { parse("0 1 0 nan\n"); }), "small.txt:1: y 'nan' is not finite");
  EXPECT_EQ(error_of([] { parse("0 1 0 1e999\n"); }), "small.txt:1: y '1e999' is not finite");
  EXPECT_EQ(error_of([] { parse("0.5 1 0 0\n"); }), "small.txt:1: frame '0.5' is not a whole number");
  EXPECT_EQ(error_of([] { parse("0 1 0 0\n10 1 1 0\n\n10 1 2 0\n"); }),
            "small.txt:4: pedestrian 1 appears twice in frame 10 (first on line 2)");
}

TEST(Recording, EmptyOrStepLessRecordingsAreErrors) {
  EXPECT_EQ(error_of([] { parse("\n\n"); }), "small.txt: no rows (expected 'frame id x y' per line)");
  EXPECT_EQ(error_of([] { parse("0 1 0 0\n10 2 0 0\n"); }),
            "small.txt: no pedestrian appears in two frames, so the frame step cannot be derived");
}

TEST(Recording, MissingFileIsAnError) {
  EXPECT_EQ(error_of([] { load_recording("/nonexistent/eth.txt"); }),
            "/nonexistent/eth.txt: cannot open the recording (No such file or directory)");
}

struct RealScene {
  const char* file;
  long frame_step;
  std::size_t frames, pedestrians;
};

// the counts data/eth_ucy/README.md gives: "frames" are the distinct frame numbers
TEST(Recording, RealScenesHaveTheReadmesCounts) {
  for (const RealScene& s :
       {RealScene{"biwi_eth.txt", 6, 1448, 360}, RealScene{"biwi_hotel.txt", 10, 1168, 390},
        RealScene{"crowds_zara01.txt", 10, 868, 148}, RealScene{"students001.txt", 10, 444, 415}}) {
    const Recording r = load_recording(std::string(SOCNAV_ETH_UCY_DIR) + "/" + s.file);
    EXPECT_EQ(r.frame_step, s.frame_step) << s.file;
    EXPECT_EQ(r.frames.size(), s.frames) << s.file;
    EXPECT_EQ(r.pedestrians.size(), s.pedestrians) << s.file;
  }
}

}  // namespace
}  // namespace socnav::sim
