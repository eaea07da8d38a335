// The Python module `socnav`: VectorEnv (vector_env.h) with the Gymnasium API and
// load_policy (loaded_policy.h). Observations, rewards, flags and labels are numpy views of
// the environment's own buffers (no copy; the next reset or step overwrites them).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>

#include "loaded_policy.h"
#include "socnav/core/error.h"
#include "vector_env.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace socnav::python {
namespace {

/// A numpy array over `data` that keeps `owner` (the VectorEnv) alive.
template <typename T>
py::array view(const py::object& owner, T* data, std::vector<py::ssize_t> shape) {
  return py::array_t<T>(std::move(shape), data, owner);
}

py::array bool_view(const py::object& owner, std::uint8_t* data, py::ssize_t n) {
  return py::array(py::dtype("?"), {n}, {py::ssize_t(1)}, data, owner);
}

py::dict observations(const py::object& self) {
  VectorEnv& env = self.cast<VectorEnv&>();
  const py::ssize_t n = env.num_envs();
  return py::dict("depth"_a = view(self, env.depth(), {n, env.height_px(), env.width_px()}),
                  "desired_force"_a = view(self, env.desired_force(), {n, 2}));
}

/// Gymnasium's vector layout: one array per key, `_key` marks the environments it holds for.
py::dict metrics(const std::vector<std::optional<eval::EpisodeMetrics>>& finished) {
  const std::size_t n = finished.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  py::array_t<bool> mask(std::vector<py::ssize_t>{py::ssize_t(n)});
  py::list outcome;
  std::vector<std::pair<const char*, py::array_t<double>>> columns;
  for (const char* key : {"collisions", "steps", "duration_s", "min_dist_m", "travel_time_s", "path_length_m",
                          "intimate_time_s", "personal_time_s", "angular_accel_rps2", "social_impulse_mps"}) {
    columns.emplace_back(key, py::array_t<double>(py::ssize_t(n)));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto& m = finished[i];
    mask.mutable_at(i) = m.has_value();
    outcome.append(m ? eval::to_string(m->outcome) : "");
    const double values[] = {m ? double(m->collisions) : nan,
                             m ? double(m->steps) : nan,
                             m ? m->duration_s : nan,
                             m && m->min_dist_m ? *m->min_dist_m : nan,
                             m && m->travel_time_s ? *m->travel_time_s : nan,
                             m ? m->path_length_m : nan,
                             m ? m->intimate_time_s : nan,
                             m ? m->personal_time_s : nan,
                             m ? m->angular_accel_rps2 : nan,
                             m ? m->social_impulse_mps : nan};
    for (std::size_t c = 0; c < columns.size(); ++c) columns[c].second.mutable_at(i) = values[c];
  }
  py::dict out("outcome"_a = py::module_::import("numpy").attr("array")(outcome, "dtype"_a = "object"));
  for (auto& [key, column] : columns) out[key] = column;
  return py::dict("metrics"_a = out, "_metrics"_a = mask);
}

py::dict infos(const py::object& self) {
  VectorEnv& env = self.cast<VectorEnv&>();
  const py::ssize_t n = env.num_envs();
  py::dict info("expert_action"_a = view(self, env.expert_action(), {n, 2}),
                "social_force"_a = view(self, env.social_force(), {n, 2}),
                "velocity_mps"_a = view(self, env.velocity_mps(), {n, 2}),
                "goal_distance_m"_a = view(self, env.goal_distance_m(), {n}),
                "episode_seed"_a = view(self, env.episode_seed(), {n}),
                "scenario_index"_a = view(self, env.scenario_index(), {n}));
  info.attr("update")(metrics(env.finished()));
  return info;
}

std::vector<std::string> as_names(const py::object& scenarios) {
  if (py::isinstance<py::str>(scenarios)) return {scenarios.cast<std::string>()};
  return scenarios.cast<std::vector<std::string>>();
}

VectorEnv make_env(const py::object& scenarios, int num_envs, std::uint64_t seed, const std::string& sim_config,
                   const std::string& sensor_config, const std::string& platform, const std::string& configs_dir,
                   double progress_per_m, double goal_bonus, double collision_penalty) {
  VectorEnvConfig c;
  c.scenarios = as_names(scenarios);
  c.num_envs = num_envs;
  c.seed = seed;
  c.configs_dir = configs_dir;
  c.sim_config = sim_config;
  c.sensor_config = sensor_config;
  c.platform = platform;
  c.reward = {progress_per_m, goal_bonus, collision_penalty};
  return VectorEnv(c);
}

py::tuple step(const py::object& self, const py::object& actions) {
  VectorEnv& env = self.cast<VectorEnv&>();
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(actions);
  if (!a) throw py::value_error("VectorEnv.step: actions must be a numeric array of shape (num_envs, 2)");
  if (a.ndim() != 2 || a.shape(0) != env.num_envs() || a.shape(1) != 2) {
    std::string shape;
    for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape(d));
    throw py::value_error("VectorEnv.step: actions must have shape (" + std::to_string(env.num_envs()) +
                          ", 2), got (" + shape + ")");
  }
  {
    const py::gil_scoped_release unlocked;
    env.step(a.data());
  }
  const py::ssize_t n = env.num_envs();
  return py::make_tuple(observations(self), view(self, env.rewards(), {n}), bool_view(self, env.terminated(), n),
                        bool_view(self, env.truncated(), n), infos(self));
}

py::array_t<float> act(LoadedPolicy& policy, const py::array_t<float, py::array::c_style | py::array::forcecast>& depth,
                       const py::array_t<float, py::array::c_style | py::array::forcecast>& desired_force) {
  if (depth.ndim() != 3 || depth.shape(1) != policy.height_px() || depth.shape(2) != policy.width_px())
    throw py::value_error("Policy.act: depth must have shape (N, " + std::to_string(policy.height_px()) + ", " +
                          std::to_string(policy.width_px()) + ")");
  if (desired_force.ndim() != 2 || desired_force.shape(0) != depth.shape(0) || desired_force.shape(1) != 2)
    throw py::value_error("Policy.act: desired_force must have shape (" + std::to_string(depth.shape(0)) + ", 2)");
  py::array_t<float> actions({depth.shape(0), py::ssize_t(2)});
  {
    const py::gil_scoped_release unlocked;
    policy.act(depth.data(), desired_force.data(), std::size_t(depth.shape(0)), actions.mutable_data());
  }
  return actions;
}

}  // namespace
}  // namespace socnav::python

PYBIND11_MODULE(socnav, m) {
  using namespace socnav::python;
  m.doc() = "socnav: the social navigation simulator, its depth camera, expert labels and policies";
  py::register_exception<socnav::Error>(m, "Error", PyExc_ValueError);

  py::class_<VectorEnv>(m, "VectorEnv")
      .def(py::init(&make_env), "scenarios"_a, "num_envs"_a = 1, "seed"_a = 0, py::kw_only(),
           "sim_config"_a = "paper", "sensor_config"_a = "paper", "platform"_a = "",
           "configs_dir"_a = SOCNAV_CONFIGS_DIR, "progress_per_m"_a = 1.0, "goal_bonus"_a = 1.0,
           "collision_penalty"_a = 1.0)
      .def(
          "reset",
          [](const py::object& self, std::optional<std::uint64_t> seed, const std::optional<py::dict>& options) {
            std::vector<std::uint64_t> episode_seeds;
            if (options && options->contains("episode_seeds"))
              episode_seeds = (*options)["episode_seeds"].cast<std::vector<std::uint64_t>>();
            self.cast<VectorEnv&>().reset(seed, episode_seeds);
            return py::make_tuple(observations(self), infos(self));
          },
          py::kw_only(), "seed"_a = py::none(), "options"_a = py::none())
      .def("step", &step, "actions"_a)
      .def_property_readonly("num_envs", &VectorEnv::num_envs)
      .def_property_readonly("depth_shape",
                             [](const VectorEnv& e) { return py::make_tuple(e.height_px(), e.width_px()); })
      .def_property_readonly("scenarios", &VectorEnv::scenario_names)
      .def_property_readonly("test_seeds", &VectorEnv::test_seeds);

  py::class_<LoadedPolicy>(m, "Policy")
      .def("act", &act, "depth"_a, "desired_force"_a)
      .def_property_readonly("kind", &LoadedPolicy::kind)
      .def_property_readonly("depth_shape",
                             [](const LoadedPolicy& p) { return py::make_tuple(p.height_px(), p.width_px()); });
  m.def("load_policy", &LoadedPolicy::load, "spec"_a, "width_px"_a = 80, "height_px"_a = 50, "seed"_a = 1u);
}
