// The Python module `socnav`: VectorEnv (vector_env.h) with the Gymnasium API and
// load_policy (loaded_policy.h). Observations, rewards, flags and labels are numpy views of
// the environment's own buffers (no copy; the next reset or step overwrites them). Spaces
// are gymnasium.spaces objects when gymnasium is installed, else socnav.Box (the same
// attributes: shape, dtype, low, high, sample, contains).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>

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

/// A box of float32 values within [low, high] everywhere, for when gymnasium is missing.
struct Box {
  std::vector<py::ssize_t> shape;
  float low = 0, high = 0;

  py::array_t<float> filled(float v) const {
    py::array_t<float> a(shape);
    std::fill(a.mutable_data(), a.mutable_data() + a.size(), v);
    return a;
  }
  bool contains(const py::object& x) const {
    const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(x);
    if (!a || a.ndim() != py::ssize_t(shape.size())) return false;
    for (std::size_t d = 0; d < shape.size(); ++d) {
      if (a.shape(py::ssize_t(d)) != shape[d]) return false;
    }
    return std::all_of(a.data(), a.data() + a.size(), [&](float v) { return v >= low && v <= high; });
  }
  py::array_t<float> sample(std::uint64_t seed) const {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> u(low, high);
    py::array_t<float> a(shape);
    std::generate(a.mutable_data(), a.mutable_data() + a.size(), [&] { return u(rng); });
    return a;
  }
};

py::object box(std::vector<py::ssize_t> shape, float low, float high) {
  try {
    const py::module_ spaces = py::module_::import("gymnasium.spaces");
    return spaces.attr("Box")(low, high, py::tuple(py::cast(shape)), py::module_::import("numpy").attr("float32"));
  } catch (const py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError)) throw;
    return py::cast(Box{std::move(shape), low, high});
  }
}

py::object space_dict(py::dict boxes) {
  try {
    return py::module_::import("gymnasium.spaces").attr("Dict")(boxes);
  } catch (const py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError)) throw;
    return std::move(boxes);
  }
}

/// Observations (depth metres, 0 = no return; the unit vector to the goal in the robot
/// frame), `rows` leading dimension when batched.
py::object observation_space(const VectorEnv& env, std::optional<py::ssize_t> rows) {
  std::vector<py::ssize_t> depth{env.height_px(), env.width_px()}, force{2};
  if (rows) depth.insert(depth.begin(), *rows), force.insert(force.begin(), *rows);
  return space_dict(
      py::dict("depth"_a = box(depth, 0.0f, float(env.depth_far_m())), "desired_force"_a = box(force, -1.0f, 1.0f)));
}

/// Actions: velocity in the robot frame over the platform's top speed; one beyond the unit
/// circle is scaled back onto it before the robot executes it.
py::object action_space(std::optional<py::ssize_t> rows) {
  std::vector<py::ssize_t> shape{2};
  if (rows) shape.insert(shape.begin(), *rows);
  return box(shape, -1.0f, 1.0f);
}

/// Seeds are unsigned 64-bit: a negative one is refused by name, not as a type mismatch.
std::uint64_t seed_value(std::int64_t seed, const char* where) {
  if (seed < 0) throw py::value_error(std::string(where) + ": seed must be 0 or more, got " + std::to_string(seed));
  return std::uint64_t(seed);
}

std::vector<std::string> as_names(const py::object& scenarios) {
  if (py::isinstance<py::str>(scenarios)) return {scenarios.cast<std::string>()};
  if (!py::isinstance<py::sequence>(scenarios)) {
    throw Error("VectorEnv: scenarios must be a name or a list of names, not " +
                std::string(py::str(scenarios.get_type().attr("__name__"))));
  }
  std::vector<std::string> names;
  for (const py::handle item : scenarios) {
    if (!py::isinstance<py::str>(item)) {
      throw Error("VectorEnv: scenarios[" + std::to_string(names.size()) + "] must be a name (str), not " +
                  std::string(py::str(item.get_type().attr("__name__"))));
    }
    names.push_back(item.cast<std::string>());
  }
  return names;
}

/// Per-environment episode seeds: non-negative integers, refused by position otherwise.
std::vector<std::uint64_t> as_seeds(const py::handle& seeds) {
  if (!py::isinstance<py::sequence>(seeds)) throw Error("VectorEnv.reset: episode_seeds must be a list of integers");
  std::vector<std::uint64_t> out;
  for (const py::handle item : seeds) {
    const std::string where = "VectorEnv.reset: episode_seeds[" + std::to_string(out.size()) + "]";
    if (!py::isinstance<py::int_>(item) || py::isinstance<py::bool_>(item)) throw Error(where + " must be an integer");
    if (py::int_(0).attr("__gt__")(item).cast<bool>()) throw Error(where + " must be 0 or more");
    try {
      out.push_back(item.cast<std::uint64_t>());
    } catch (const py::cast_error&) {
      throw Error(where + " must be below 2**64");
    }
  }
  return out;
}

/// The frame size of an untrained policy: what the network's layers can be built for.
void check_frame_size(int width_px, int height_px) {
  if (width_px < 8 || width_px > 4096 || height_px < 8 || height_px > 4096) {
    throw Error("load_policy: width_px and height_px must be within [8, 4096], got " + std::to_string(width_px) +
                " x " + std::to_string(height_px));
  }
}

VectorEnv make_env(const py::object& scenarios, int num_envs, std::int64_t seed, const std::string& sim_config,
                   const std::string& sensor_config, const std::string& platform, const std::string& configs_dir,
                   double progress_per_m, double goal_bonus, double collision_penalty) {
  VectorEnvConfig c;
  c.scenarios = as_names(scenarios);
  c.num_envs = num_envs;
  c.seed = seed_value(seed, "VectorEnv");
  c.configs_dir = configs_dir;
  c.sim_config = sim_config;
  c.sensor_config = sensor_config;
  c.platform = platform;
  c.reward = {progress_per_m, goal_bonus, collision_penalty};
  return VectorEnv(c);
}

py::tuple step(const py::object& self, const py::object& actions) {
  VectorEnv& env = self.cast<VectorEnv&>();
  // a complex array would lose its imaginary part and a masked one its mask: neither is an action
  if (py::module_::import("numpy.ma").attr("isMaskedArray")(actions).cast<bool>()) {
    throw Error("VectorEnv.step: actions must be a plain array, not a masked one (fill it first)");
  }
  const py::array given = py::array::ensure(actions);
  if (given && (given.dtype().kind() == 'c' || given.dtype().kind() == 'O' || given.dtype().kind() == 'U')) {
    throw Error("VectorEnv.step: actions must be real numbers, not of dtype " +
                std::string(py::str(given.dtype())));
  }
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(actions);
  if (!a) throw py::value_error("VectorEnv.step: actions must be a numeric array of shape (num_envs, 2)");
  if (a.ndim() != 2 || a.shape(0) != env.num_envs() || a.shape(1) != 2) {
    std::string shape;
    for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape(d));
    throw py::value_error("VectorEnv.step: actions must have shape (" + std::to_string(env.num_envs()) + ", 2), got (" +
                          shape + ")");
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
  const float* first = depth.data();
  if (const float* bad = std::find_if(first, first + depth.size(), [](float v) { return !std::isfinite(v); });
      bad != first + depth.size()) {
    const py::ssize_t pixels = depth.shape(1) * depth.shape(2), at = bad - first;
    throw py::value_error("Policy.act: depth[" + std::to_string(at / pixels) + "] holds " + std::to_string(*bad) +
                          " at pixel " + std::to_string(at % pixels) +
                          ": depth must be finite metres (0 where the camera has no return)");
  }
  py::array_t<float> actions({depth.shape(0), py::ssize_t(2)});
  {
    const py::gil_scoped_release unlocked;
    policy.act(depth.data(), desired_force.data(), std::size_t(depth.shape(0)), actions.mutable_data());
  }
  return actions;
}

/// A policy to act in `env` must see its frames and be trained for its robot.
/// How to make an environment that drives `platform`: its preset's name where the configs
/// hold one of that name and those values, else a YAML file of them (VectorEnv takes a
/// path wherever it takes a name).
std::string platform_advice(const sim::PlatformSpec& platform, const std::string& configs_dir) {
  const std::filesystem::path preset = std::filesystem::path(configs_dir) / "platforms" / (platform.name + ".yaml");
  if (std::filesystem::is_regular_file(preset) &&
      sim::platform_yaml(sim::load_platform(preset.string())) == sim::platform_yaml(platform)) {
    return "make the VectorEnv with platform='" + platform.name + "'";
  }
  return "make the VectorEnv with platform= the path of a YAML file of platform " + platform.name +
         " (in the layout of configs/platforms/*.yaml)";
}

LoadedPolicy load_policy(const std::string& spec, int width_px, int height_px, std::int64_t seed,
                         const VectorEnv* env) {
  if (env) width_px = env->width_px(), height_px = env->height_px();
  check_frame_size(width_px, height_px);
  LoadedPolicy policy = LoadedPolicy::load(spec, width_px, height_px, unsigned(seed_value(seed, "load_policy")));
  if (!env) return policy;
  if (policy.width_px() != env->width_px() || policy.height_px() != env->height_px()) {
    throw Error("load_policy " + spec + ": sees " + std::to_string(policy.width_px()) + " x " +
                std::to_string(policy.height_px()) + " depth frames, the environment renders " +
                std::to_string(env->width_px()) + " x " + std::to_string(env->height_px()));
  }
  if (policy.camera()) {
    if (const std::string d = sensors::camera_difference(*policy.camera(), env->camera(), false); !d.empty()) {
      throw Error("load_policy " + spec + ": trained on another camera than the environment renders (" + d +
                  ": its value, then the environment's): make the VectorEnv with sensor_config= the sensor config "
                  "of the data set it learned from");
    }
  }
  if (!policy.platform()) return policy;
  for (int i = 0; i < env->num_envs(); ++i) {
    const sim::PlatformSpec& drives = env->platform(std::size_t(i));
    if (sim::platform_yaml(drives) == sim::platform_yaml(*policy.platform())) continue;
    throw Error("load_policy " + spec + ": trained for platform " + sim::platform_summary(*policy.platform()) +
                ", but environment " + std::to_string(i) + " drives " + sim::platform_summary(drives) + ": " +
                platform_advice(*policy.platform(), env->configs_dir()));
  }
  return policy;
}

}  // namespace
}  // namespace socnav::python

PYBIND11_MODULE(socnav, m) {
  using namespace socnav::python;
  m.doc() = "socnav: the social navigation simulator, its depth camera, expert labels and policies";
  // every array crosses as numpy's: an interpreter without it (a pyenv python3 first on
  // PATH) fails here, naming the one the module was built for, not at the first reset
  try {
    py::module_::import("numpy");
  } catch (py::error_already_set&) {
    const std::string running = py::module_::import("sys").attr("executable").cast<std::string>();
    throw py::import_error("socnav needs numpy, which " + running + " does not have: the module was built for " +
                           SOCNAV_PYTHON_EXECUTABLE + "; run your script with it (" + SOCNAV_PYTHON_EXECUTABLE +
                           " script.py)");
  }
  // the message decoded with replacement: a file name or YAML text of invalid UTF-8 left
  // pybind11's own translation an empty message
  static py::exception<socnav::Error> error_type(m, "Error", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const socnav::Error& e) {
      const std::string text = e.what();
      PyObject* message = PyUnicode_DecodeUTF8(text.data(), py::ssize_t(text.size()), "replace");
      PyErr_SetObject(error_type.ptr(), message);
      Py_XDECREF(message);
    } catch (const std::bad_alloc&) {
      PyErr_SetString(error_type.ptr(), "socnav: out of memory (a size too large for this machine?)");
    }
  });

  py::class_<Box>(m, "Box", "float32 values within [low, high], in gymnasium.spaces.Box's terms")
      .def_property_readonly("shape", [](const Box& b) { return py::tuple(py::cast(b.shape)); })
      .def_property_readonly("dtype", [](const Box&) { return py::dtype("float32"); })
      .def_property_readonly("low", [](const Box& b) { return b.filled(b.low); })
      .def_property_readonly("high", [](const Box& b) { return b.filled(b.high); })
      .def("contains", &Box::contains, "x"_a)
      .def("__contains__", &Box::contains, "x"_a)
      .def("sample", &Box::sample, "seed"_a = 0u)
      .def("__repr__", [](const Box& b) {
        std::string shape;
        for (const py::ssize_t d : b.shape) shape += std::to_string(d) + ",";
        return "Box(" + std::to_string(b.low) + ", " + std::to_string(b.high) + ", (" + shape + "), float32)";
      });

  py::class_<VectorEnv>(m, "VectorEnv")
      .def(py::init(&make_env), "scenarios"_a, "num_envs"_a = 1, "seed"_a = 0, py::kw_only(), "sim_config"_a = "paper",
           "sensor_config"_a = "paper", "platform"_a = "", "configs_dir"_a = SOCNAV_CONFIGS_DIR,
           "progress_per_m"_a = 1.0, "goal_bonus"_a = 1.0, "collision_penalty"_a = 1.0)
      .def(
          "reset",
          [](const py::object& self, std::optional<std::int64_t> seed, const std::optional<py::dict>& options) {
            std::vector<std::uint64_t> episode_seeds;
            if (options && options->contains("episode_seeds"))
              episode_seeds = as_seeds((*options)["episode_seeds"]);
            std::optional<std::uint64_t> start;
            if (seed) start = seed_value(*seed, "VectorEnv.reset");
            self.cast<VectorEnv&>().reset(start, episode_seeds);
            return py::make_tuple(observations(self), infos(self));
          },
          py::kw_only(), "seed"_a = py::none(), "options"_a = py::none())
      .def("step", &step, "actions"_a)
      .def("close", &VectorEnv::close, "ends the environment: reset and step raise socnav.Error after it")
      .def_property_readonly("closed", &VectorEnv::closed)
      .def("__enter__", [](const py::object& self) { return self; })
      .def("__exit__", [](VectorEnv& e, const py::args&) { e.close(); })
      .def_property_readonly("single_observation_space",
                             [](const VectorEnv& e) { return observation_space(e, std::nullopt); })
      .def_property_readonly("observation_space", [](const VectorEnv& e) { return observation_space(e, e.num_envs()); })
      .def_property_readonly("single_action_space", [](const VectorEnv&) { return action_space(std::nullopt); })
      .def_property_readonly("action_space", [](const VectorEnv& e) { return action_space(e.num_envs()); })
      .def_property_readonly("num_envs", &VectorEnv::num_envs)
      .def_property_readonly("depth_shape",
                             [](const VectorEnv& e) { return py::make_tuple(e.height_px(), e.width_px()); })
      .def_property_readonly("scenarios", &VectorEnv::scenario_names)
      .def_property_readonly("test_seeds", &VectorEnv::test_seeds);

  py::class_<LoadedPolicy>(m, "Policy")
      .def("act", &act, "depth"_a, "desired_force"_a)
      .def_property_readonly("kind", &LoadedPolicy::kind)
      .def_property_readonly("platform",
                             [](const LoadedPolicy& p) {
                               return p.platform() ? py::object(py::str(p.platform()->name)) : py::object(py::none());
                             })
      .def_property_readonly("depth_shape",
                             [](const LoadedPolicy& p) { return py::make_tuple(p.height_px(), p.width_px()); });
  m.def("load_policy", &load_policy, "spec"_a, "width_px"_a = 80, "height_px"_a = 50, "seed"_a = 1, py::kw_only(),
        "env"_a = nullptr,
        "a checkpoint (.pt), a policy file (.socnav) or 'untrained'; with env=, one that cannot act in it "
        "(other frames, another robot) is refused");
}
