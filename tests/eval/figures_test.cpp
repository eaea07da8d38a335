#include "socnav/eval/figures.h"

#include <cairo.h>
#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/eval/line_plot.h"
#include "socnav/eval/trajectory_figure.h"
#include "test_trajectories.h"

namespace socnav::eval {
namespace {

using testing::Mover;
using testing::robot_pass;
using testing::TempFolder;

struct Rgb {
  int r, g, b;
};

class Png {
 public:
  explicit Png(const std::string& path)
      : surface_(cairo_image_surface_create_from_png(path.c_str()), &cairo_surface_destroy) {}
  bool ok() const { return cairo_surface_status(surface_.get()) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface_.get()); }
  int height() const { return cairo_image_surface_get_height(surface_.get()); }
  Rgb at(int x, int y) const {
    const unsigned char* row =
        cairo_image_surface_get_data(surface_.get()) + y * cairo_image_surface_get_stride(surface_.get());
    const uint32_t px = reinterpret_cast<const uint32_t*>(row)[x];
    return {int(px >> 16 & 0xff), int(px >> 8 & 0xff), int(px & 0xff)};
  }
  template <typename Pred>
  int count(Pred pred) const {
    int n = 0;
    cairo_surface_flush(surface_.get());
    for (int y = 0; y < height(); ++y) {
      for (int x = 0; x < width(); ++x) n += pred(at(x, y)) ? 1 : 0;
    }
    return n;
  }

 private:
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface_;
};

bool red(const Rgb& c) { return c.r > 150 && c.g < 110 && c.b < 110; }
bool blue(const Rgb& c) { return c.b > 150 && c.r < 130 && c.b > c.g + 40; }
bool white(const Rgb& c) { return c.r > 240 && c.g > 240 && c.b > 240; }

void expect_svg(const std::string& path) {
  const std::string svg = read_file(path);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_GT(svg.size(), 2000u) << "an SVG with drawing in it";
}

TEST(TrajectoryFigure, RobotPathIsRedAndPedestrianPathBlue) {
  const TempFolder dir("trajectory_figure");
  // robot along y = 0 from x = 0 to 10; a pedestrian walking back along y = 2
  const sim::Trajectory t = robot_pass({Mover{Vec2(10, 2), Vec2(-1, 0), kPi}});
  const std::vector<FigurePanel> panels = {{"passing", {&t}}};
  write_trajectory_figure(dir.file("fig.png"), panels, 1);
  const Png png(dir.file("fig.png"));
  ASSERT_TRUE(png.ok());
  for (double x = 0.5; x < 9.6; x += 0.5) {
    const Vec2 robot_px = trajectory_figure_pixel(panels, 1, 0, Vec2(x, 0.0));
    EXPECT_TRUE(red(png.at(int(robot_px.x()), int(robot_px.y())))) << "robot path at x = " << x;
    const Vec2 ped_px = trajectory_figure_pixel(panels, 1, 0, Vec2(x, 2.0));
    EXPECT_TRUE(blue(png.at(int(ped_px.x()), int(ped_px.y())))) << "pedestrian path at x = " << x;
    const Vec2 between = trajectory_figure_pixel(panels, 1, 0, Vec2(x, 1.0));
    EXPECT_TRUE(white(png.at(int(between.x()), int(between.y())))) << "nothing drawn between the paths";
  }
}

// a recorded person who enters at (5, 2) at 5 s: their wait offstage widens nothing and
// their entrance draws no line across the panel
TEST(TrajectoryFigure, SomeoneOffstageIsLeftOutOfTheViewAndThePaths) {
  const TempFolder dir("trajectory_figure_offstage");
  sim::Trajectory t = robot_pass({Mover{Vec2(10, 2), Vec2(-1, 0), kPi}});
  for (std::size_t k = 0; k < 50; ++k) t.frames[k][1].position = sim::offstage_position(1);
  const std::vector<FigurePanel> panels = {{"crowd", {&t}}};
  write_trajectory_figure(dir.file("fig.png"), panels, 1);
  const Png png(dir.file("fig.png"));
  ASSERT_TRUE(png.ok());
  const sim::Trajectory on_stage_only = robot_pass({Mover{Vec2(10, 2), Vec2(-1, 0), kPi}});
  const std::vector<FigurePanel> reference = {{"crowd", {&on_stage_only}}};
  EXPECT_EQ(trajectory_figure_pixel(panels, 1, 0, Vec2(3, 1)), trajectory_figure_pixel(reference, 1, 0, Vec2(3, 1)))
      << "the same view as if they had always been there";
  for (double x = 5.5; x < 9.6; x += 0.5) {
    const Vec2 ped_px = trajectory_figure_pixel(panels, 1, 0, Vec2(x, 2.0));
    EXPECT_TRUE(white(png.at(int(ped_px.x()), int(ped_px.y())))) << "not there before 5 s, x = " << x;
  }
  for (double x = 0.5; x < 4.6; x += 0.5) {
    const Vec2 ped_px = trajectory_figure_pixel(panels, 1, 0, Vec2(x, 2.0));
    EXPECT_TRUE(blue(png.at(int(ped_px.x()), int(ped_px.y())))) << "walked from 5 s on, x = " << x;
  }
}

// Fig. 8 of six scenarios is 3,120 px wide and shown at a page's width (about 1,100 px):
// its panel titles must be drawn large enough to read there (11 px), on two lines where a
// long policy and scenario name would not fit the panel.
TEST(TrajectoryFigure, PanelTitlesOfAWideFigureReadAtAPagesWidth) {
  const TempFolder dir("trajectory_titles");
  const sim::Trajectory t = robot_pass({Mover{Vec2(10, 2), Vec2(-1, 0), kPi}});
  std::vector<FigurePanel> panels(6, FigurePanel{"bc: passing", {&t}});
  panels[1].title = "gail_quick_last: group_passing_between";
  write_trajectory_figure(dir.file("fig.png"), panels, 6);
  const Png png(dir.file("fig.png"));
  ASSERT_TRUE(png.ok());
  const double on_page = 1100.0 / png.width();
  // the rows of dark ink in a panel's top band: the title's height
  const auto ink_rows = [&](int x0) {
    int first = -1, last = -1;
    for (int y = 0; y < 160; ++y) {
      for (int x = x0 + 2; x < x0 + 500; ++x) {
        const Rgb c = png.at(x, y);
        if (c.r < 90 && c.g < 90 && c.b < 90) {
          if (first < 0) first = y;
          last = y;
          break;
        }
      }
    }
    return std::pair{first, last};
  };
  const auto [top, bottom] = ink_rows(0);
  ASSERT_GE(top, 0) << "no title drawn";
  // "bc: passing": ascender to descender is about 0.9 of the font size
  EXPECT_GE((bottom - top) * on_page, 0.8 * 11.0)
      << "title " << bottom - top << " px tall in a " << png.width() << " px figure";
  const int panel = png.width() / 6;
  const auto [top2, bottom2] = ink_rows(panel);
  EXPECT_GT(bottom2 - top2, 1.6 * (bottom - top)) << "the long title takes two lines";
  // and it stays inside its panel: nothing dark at the right edge of its band
  for (int y = top2; y <= bottom2; ++y) {
    const Rgb c = png.at(2 * panel - 4, y);
    EXPECT_FALSE(c.r < 90 && c.g < 90 && c.b < 90) << "row " << y;
  }
}

TEST(TrajectoryFigure, ObstaclesAreDrawnWhereTheyStand) {
  const TempFolder dir("trajectory_obstacles");
  sim::Trajectory t = robot_pass({Mover{Vec2(10, 2), Vec2(-1, 0), kPi}});
  sim::Obstacle pillar;
  pillar.centre = {4.0, -1.0};
  pillar.radius_m = 0.4;
  sim::Obstacle crate;
  crate.shape = sim::ObstacleShape::Box;
  crate.centre = {7.0, -1.0};
  crate.half_size_m = {0.8, 0.2};
  crate.yaw_rad = kPi / 2;  // turned upright: 0.4 m wide, 1.6 m tall on the page
  t.obstacles = {pillar, crate};
  const std::vector<FigurePanel> panels{{"with obstacles", {&t}}};
  write_trajectory_figure(dir.file("fig.png"), panels);
  const Png png(dir.file("fig.png"));
  ASSERT_TRUE(png.ok());
  const auto brown = [](const Rgb& c) {
    return std::abs(c.r - 156) < 20 && std::abs(c.g - 124) < 20 && std::abs(c.b - 88) < 20;
  };
  const auto pixel = [&](const Vec2& p) {
    const Vec2 px = trajectory_figure_pixel(panels, 1, 0, p);
    return png.at(int(px.x()), int(px.y()));
  };
  for (const Vec2& inside : {Vec2(4.0, -1.0), Vec2(4.25, -0.8), Vec2(7.0, -1.7), Vec2(7.0, -0.3), Vec2(7.1, -1.0)}) {
    EXPECT_TRUE(brown(pixel(inside))) << "inside at " << inside.transpose();
  }
  // the box's yaw holds: beside it in x (where it would reach unturned) is empty
  for (const Vec2& outside : {Vec2(4.0, -1.6), Vec2(7.6, -1.0), Vec2(6.4, -1.0)}) {
    EXPECT_TRUE(white(pixel(outside))) << "outside at " << outside.transpose();
  }
}

TEST(TrajectoryFigure, SvgByExtensionAndUnknownExtensionRefused) {
  const TempFolder dir("trajectory_svg");
  const sim::Trajectory t = robot_pass({Mover{Vec2(10, 2), Vec2(-1, 0), kPi}});
  write_trajectory_figure(dir.file("fig.svg"), {{"passing", {&t}}});
  expect_svg(dir.file("fig.svg"));
  EXPECT_THROW(write_trajectory_figure(dir.file("fig.jpg"), {{"passing", {&t}}}), Error);
  EXPECT_FALSE(std::filesystem::exists(dir.file("fig.jpg")));
}

std::vector<EpisodeSet> sets() {
  const Mover near{Vec2(5, 0.6), Vec2::Zero(), -0.5 * kPi};
  const Mover far{Vec2(5, 1.2), Vec2::Zero(), -0.5 * kPi};
  return {EpisodeSet{"bc", "passing", {robot_pass({near}), robot_pass({far})}},
          EpisodeSet{"gail", "passing", {robot_pass({far}), robot_pass({far})}}};
}

TEST(PolicyTrajectories, OnePanelPerPolicyAndScenarioWithRobotRed) {
  const TempFolder dir("policy_grid");
  std::vector<EpisodeSet> s = sets();
  s.push_back(EpisodeSet{"bc", "crossing", {robot_pass({}, sim::EpisodeOutcome::ReachedGoal)}});
  s.back().trajectories[0].scenario = "crossing";
  write_policy_trajectories(dir.file("fig8.png"), s);
  const Png png(dir.file("fig8.png"));
  ASSERT_TRUE(png.ok());
  // two policies (rows) by two scenarios (columns) of 520 x 400 panels
  EXPECT_EQ(png.width(), 2 * 520);
  EXPECT_EQ(png.height(), 2 * 400);
  EXPECT_GT(png.count(red), 200);
  write_policy_trajectories(dir.file("fig8.svg"), s);
  expect_svg(dir.file("fig8.svg"));
}

TEST(RatioBoxplot, BoxesInThePolicyColoursAndSvg) {
  const TempFolder dir("boxplot");
  const Evaluation ev = evaluate(sets(), MetricsConfig{});
  write_ratio_boxplot(dir.file("fig7_min_dist.png"), ev, RatioMetric::MinDist);
  const Png png(dir.file("fig7_min_dist.png"));
  ASSERT_TRUE(png.ok());
  // the reference is green, the second policy blue
  EXPECT_GT(png.count([](const Rgb& c) { return c.g > c.r + 40 && c.g > c.b + 40; }), 100);
  EXPECT_GT(png.count([](const Rgb& c) { return c.b > c.r + 40 && c.b > c.g + 20; }), 100);
  write_ratio_boxplot(dir.file("fig7_travel_time.svg"), ev, RatioMetric::TravelTime);
  expect_svg(dir.file("fig7_travel_time.svg"));
}

// One scenario (what the README's own-scenario command makes): the figure was as wide as
// one scenario's boxes, and the title and the legend were cut at its edges. Now no ink
// touches the left or right edge in the title and legend rows.
TEST(RatioBoxplot, OneScenarioStillShowsTheWholeTitleAndLegend) {
  const TempFolder dir("boxplot_one");
  std::vector<EpisodeSet> s = sets();
  s.push_back(EpisodeSet{"a_third_policy_with_a_long_name", "passing", s[1].trajectories});
  const Evaluation ev = evaluate(s, MetricsConfig{});
  ASSERT_EQ(ev.scenarios.size(), 1u);
  write_ratio_boxplot(dir.file("fig7.png"), ev, RatioMetric::MinDist);
  const Png png(dir.file("fig7.png"));
  ASSERT_TRUE(png.ok());
  for (int y = 0; y < 55; ++y) {
    for (const int x : {0, 1, 2, png.width() - 3, png.width() - 2, png.width() - 1}) {
      ASSERT_TRUE(white(png.at(x, y))) << "ink at (" << x << ", " << y << ") of a " << png.width() << " px figure";
    }
  }
}

// BC's action loss spans 0.03-0.09, inside one decade: the decades alone gave it no tick
// at all, 1-2-5 gives one (0.05), so every mantissa: 0.03, 0.04, ..., 0.09.
TEST(LogAxisTicks, AnAxisWithinOneDecadeStillGetsSeveralTicks) {
  const std::vector<double> within = log_axis_ticks(0.03, 0.09);
  ASSERT_EQ(within.size(), 7u);
  for (std::size_t i = 0; i < within.size(); ++i) EXPECT_NEAR(within[i], 0.03 + 0.01 * double(i), 1e-12);
  // across decades, 1, 2 and 5 of each
  const std::vector<double> wide = log_axis_ticks(0.15, 30);
  const std::vector<double> expected{0.2, 0.5, 1, 2, 5, 10, 20};
  ASSERT_EQ(wide.size(), expected.size());
  for (std::size_t i = 0; i < wide.size(); ++i) EXPECT_NEAR(wide[i], expected[i], 1e-9);
  EXPECT_TRUE(log_axis_ticks(0, 1).empty());
  EXPECT_TRUE(log_axis_ticks(1, std::numeric_limits<double>::infinity()).empty());
}

// a diverged training (an action of 3e38 in a data set made the loss inf) looped forever
// in the tick loop until memory ran out: the plot skips what is not finite
TEST(LinePlot, NonFiniteAndHugeValuesStillGiveAPlot) {
  const TempFolder dir("nonfinite_plot");
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (const bool log_y : {true, false}) {
    PlotPanel p{"loss", "epoch", "loss", log_y, {}};
    p.series.push_back(Series{"train", 0, 0, 1, {1, 2, 3, 4}, {0.5, inf, nan, 3e300}, {}});
    p.series.push_back(Series{"held out", 1, 0, 0, {1, 2, 3, 4}, {0.4, 0.3, 1e-300, 0.2}, {0.1, nan, inf, 0.1}});
    const std::string path = dir.file(log_y ? "log.png" : "linear.png");
    write_line_plot(path, {p});
    EXPECT_TRUE(Png(path).ok());
  }
}

}  // namespace
}  // namespace socnav::eval
