#pragma once
// A small synthetic data set whose labels are a known function of the inputs: a person-
// like blob left or right of centre pushes the social force sideways, and the action is
// the desired force plus that push.

#include <cmath>
#include <filesystem>
#include <string>

#include "socnav/core/rng.h"
#include "socnav/data/dataset.h"

namespace socnav::learn::testing {

inline data::Sample tiny_sample(Rng& rng, int height, int width) {
  data::Sample s;
  s.depth.assign(std::size_t(height) * width, 0.0f);
  s.rgb.assign(std::size_t(height) * width * 3, 0);
  const bool left = rng.uniform() < 0.5;
  const double distance = rng.uniform(1.0, 3.0);
  const int c0 = left ? width / 8 : width / 2 + width / 8, c1 = c0 + width / 4;
  for (int r = height / 4; r < height; ++r) {
    for (int c = c0; c < c1; ++c) s.depth[std::size_t(r) * width + c] = float(distance);
  }
  const double angle = rng.uniform(-0.8, 0.8);
  s.desired_force = {float(std::cos(angle)), float(std::sin(angle))};
  const double push = (left ? -1.0 : 1.0) * 0.5 / distance;
  s.social_force = {float(-0.2 / distance), float(push)};
  s.action = {float(0.8 * s.desired_force[0]), float(0.8 * s.desired_force[1] + push)};
  return s;
}

inline void append_tiny_episodes(data::DatasetWriter& writer, int episodes, int per_episode, int height, int width) {
  Rng rng(99);
  for (int e = 0; e < episodes; ++e) {
    for (int k = 0; k < per_episode; ++k) {
      data::Sample s = tiny_sample(rng, height, width);
      s.episode = e;
      s.step = k;
      s.split = e % 4 == 3 ? data::Split::Eval : data::Split::Train;
      writer.append(s);
    }
    writer.end_episode();
  }
}

inline std::string tiny_dataset_path(const std::string& name) {
  const std::string path = (std::filesystem::temp_directory_path() / ("socnav_tiny_" + name + ".h5")).string();
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".partial");
  return path;
}

/// `episodes` episodes of `per_episode` pairs; every 4th episode is held out. Marked
/// complete, as the collector marks a finished collection.
inline std::string write_tiny_dataset(const std::string& name, int episodes = 20, int per_episode = 12, int height = 50,
                                      int width = 80) {
  const std::string path = tiny_dataset_path(name);
  data::DatasetWriter writer(path, {height, width}, {{"purpose", "test"}});
  append_tiny_episodes(writer, episodes, per_episode, height, width);
  writer.finish({{"complete", "true"}});
  return path;
}

/// The `.partial` file that an interrupted collection leaves; returns its path.
inline std::string write_unfinished_tiny_dataset(const std::string& name) {
  const std::string path = tiny_dataset_path(name);
  data::DatasetWriter writer(path, {50, 80}, {{"purpose", "test"}});
  append_tiny_episodes(writer, 4, 8, 50, 80);
  return path + ".partial";
}

}  // namespace socnav::learn::testing
