// The Python module multinav._multinav (pybind11): scenes, runs, Python planners and rendering, on
// the same functions as the `multinav` command line, so results and error messages are the same.
// The pure-Python package around it (tools/python/multinav/__init__.py) is the documented API.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "coordination/report.hpp"
#include "coordination/result_fields.hpp"
#include "coordination/run.hpp"
#include "coordination/simulation.hpp"
#include "planners/planner.hpp"
#include "render/palette.hpp"
#include "render/render.hpp"
#include "scenes/foundation/file_io.hpp"
#include "scenes/scene.hpp"
#include "tools/admission.hpp"
#include "tools/cli_common.hpp"
#include "tools/run_setup.hpp"

namespace py = pybind11;

namespace multinav::python {
namespace {

// Records for numpy structured arrays (contacts and decisions).
struct ContactRecord {
  double t;
  std::int32_t a, b;  // robot indices into the scene; b = -1 for the wall
  double x, y;
};
struct DecisionRecord {
  std::int32_t interval, round, robot, critical;
  double distance_m, angle_rad, deviation_rad, accel;
  std::int32_t role;  // index into ROLES (kRoleNames)
};

/// A Python value as JSON, as `--param NAME=VALUE` would give it: a number that is not finite
/// (nan, inf) is refused with the command line's words, not the JSON library's.
nlohmann::json to_json(const std::string& name, const py::handle& value) {
  const auto dumps = py::module_::import("json").attr("dumps");
  std::string text;
  try {
    text = py::cast<std::string>(dumps(value, py::arg("allow_nan") = false));
  } catch (py::error_already_set& e) {
    const std::string repr = py::cast<std::string>(py::repr(value));
    if (e.matches(PyExc_ValueError)) throw cli::non_finite_param("params", name, repr);
    throw cli::UsageError("params " + name + "=" + repr + ": not a parameter value (" +
                          py::cast<std::string>(py::str(value.get_type().attr("__name__"))) +
                          "; give a number, a string or a bool)");
  }
  return nlohmann::json::parse(text);
}

py::object from_json(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

ParamOverrides to_overrides(const py::object& params) {
  ParamOverrides out;
  if (params.is_none()) return out;
  for (const auto& [key, value] : py::cast<py::dict>(params)) {
    const std::string name = py::cast<std::string>(py::str(key));
    out.emplace_back(name, to_json(name, value));
  }
  return out;
}

/// A scene given as a Scene object, or a path / built-in name (as `multinav run SCENE`).
cli::LoadedScene to_scene(const py::object& scene) {
  if (py::isinstance<cli::LoadedScene>(scene)) return py::cast<cli::LoadedScene>(scene);
  return cli::load_scene_arg(py::cast<std::string>(py::str(scene)));
}

/// The columns of Simulation.states and PlanRequest.robots, defined once: the robot's state, then
/// its model's fields (kRobotModelFields); the module exports the names as STATE_COLUMNS.
struct StateColumn {
  const char* name;
  double (*value)(const RobotView&);
};
constexpr StateColumn kStateColumns[] = {
    {"id", [](const RobotView& v) { return double(v.id); }},
    {"x_m", [](const RobotView& v) { return v.state.p.x(); }},
    {"y_m", [](const RobotView& v) { return v.state.p.y(); }},
    {"heading_rad", [](const RobotView& v) { return v.state.heading; }},
    {"v_m_s", [](const RobotView& v) { return v.state.v; }},
    {"goal_x_m", [](const RobotView& v) { return v.goal.x(); }},
    {"goal_y_m", [](const RobotView& v) { return v.goal.y(); }},
    // 0 moving, 1 final approach, 2 parked (RobotPhase)
    {"phase", [](const RobotView& v) { return double(int(v.phase)); }},
};
constexpr auto kStateColumnCount = static_cast<py::ssize_t>(std::size(kStateColumns));
constexpr auto kColumnCount =
    kStateColumnCount + static_cast<py::ssize_t>(std::size(kRobotModelFields));

py::array_t<double> states_array(std::span<const RobotView> robots) {
  const auto n = static_cast<py::ssize_t>(robots.size());
  py::array_t<double> a({n, kColumnCount});
  auto m = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const RobotView& robot = robots[static_cast<std::size_t>(i)];
    py::ssize_t k = 0;
    for (const StateColumn& column : kStateColumns) m(i, k++) = column.value(robot);
    for (const RobotModelField& f : kRobotModelFields) m(i, k++) = robot.model.*f.model;
  }
  return a;
}

/// A robot model's fields by name: every field of `model`.
void put_model(py::dict& d, const RobotModel& model) {
  for (const RobotModelField& f : kRobotModelFields) {
    d[py::str(f.name.data(), f.name.size())] = model.*f.model;
  }
}

/// The scene's robots as dicts: id, start, goal, heading_deg, speed, and the model's fields the
/// robot sets (None where it leaves them to the parameters in force).
py::list scene_robots(const Scene& scene) {
  py::list out;
  for (const RobotSpec& r : scene.robots) {
    py::dict d;
    d["id"] = r.id;
    d["start"] = py::make_tuple(r.start.x(), r.start.y());
    d["goal"] = py::make_tuple(r.goal.x(), r.goal.y());
    d["heading_deg"] = r.heading_deg;
    d["speed"] = r.speed;
    for (const RobotModelField& f : kRobotModelFields) {
      const std::optional<double>& value = r.model.*f.override;
      d[py::str(f.name.data(), f.name.size())] =
          value ? py::object(py::float_(*value)) : py::none();
    }
    out.append(d);
  }
  return out;
}

/// The scene with robot `id`'s model fields set (None: back to the parameters in force), checked
/// as a scene file with those keys would be: written as the file, read back by the scene reader
/// (types) and validated against the parameters in force over `preset` (limits, relations,
/// geometry at the robot's radius), so the messages are the file's, naming the scene's source.
cli::LoadedScene with_robot_model(const cli::LoadedScene& loaded, int id, const std::string& preset,
                                  const py::kwargs& fields) {
  nlohmann::json file = nlohmann::json::parse(format_scene(loaded.scene));
  nlohmann::json* robot = nullptr;
  for (nlohmann::json& r : file["robots"]) {
    if (r["id"] == id) robot = &r;
  }
  if (!robot) {
    throw std::invalid_argument("with_robot_model: " + loaded.source + " has no robot " +
                                std::to_string(id));
  }
  for (const auto& [key, value] : fields) {
    const std::string name = py::cast<std::string>(py::str(key));
    const bool is_field = std::any_of(kRobotModelFields.begin(), kRobotModelFields.end(),
                                      [&](const RobotModelField& f) { return f.name == name; });
    if (!is_field) {
      std::string names;
      for (const RobotModelField& f : kRobotModelFields) {
        names += (names.empty() ? "" : ", ") + std::string(f.name);
      }
      throw std::invalid_argument("with_robot_model: " + name +
                                  " is not a field of a robot's model (" + names + ")");
    }
    if (value.is_none()) {
      robot->erase(name);
    } else {
      (*robot)[name] = to_json(name, value);
    }
  }
  cli::LoadedScene out{parse_scene(file.dump(), loaded.source), loaded.source, loaded.path};
  cli::resolve_run_params(out, cli::parse_preset_arg(preset), {});
  return out;
}

py::array_t<ContactRecord> contacts_array(const std::vector<ContactEvent>& c) {
  py::array_t<ContactRecord> a(static_cast<py::ssize_t>(c.size()));
  auto v = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < c.size(); ++i) {
    v(i) = {c[i].t, c[i].a, c[i].b, c[i].point.x(), c[i].point.y()};
  }
  return a;
}

py::array_t<DecisionRecord> decisions_array(const std::vector<Decision>& d) {
  py::array_t<DecisionRecord> a(static_cast<py::ssize_t>(d.size()));
  auto v = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < d.size(); ++i) {
    v(i) = {d[i].interval,  d[i].round,         d[i].robot, d[i].critical, d[i].distance_m,
            d[i].angle_rad, d[i].deviation_rad, d[i].accel, int(d[i].role)};
  }
  return a;
}

/// What a Python planner sees: the request's numbers, the snapshot as an array, the parameters.
struct PyRequest {
  double distance_m = 0, angle_rad = 0;
  int self = -1, critical = -1;
  /// One row per robot, kStateColumns.
  py::array_t<double> robots;
  py::array_t<int> neighbors;
  py::dict params;
};

/// A planner written in Python: any object with plan(request) -> (deviation_rad, accel).
class PyPlanner final : public Planner {
 public:
  PyPlanner(py::object obj, std::string name) : obj_(std::move(obj)), name_(std::move(name)) {}
  ~PyPlanner() override {
    py::gil_scoped_acquire gil;  // drop the references here: the members die after `gil`
    obj_ = py::object();
    params_ = py::object();
  }
  std::string_view name() const override { return name_; }

  PlanCommand plan(const PlanRequest& r) const override {
    py::gil_scoped_acquire gil;  // run() released it; the planner runs Python
    if (params_key_ != &r.params) {
      params_ = from_json(params_to_json(r.params));
      params_key_ = &r.params;
    }
    PyRequest req;
    req.distance_m = r.distance_m;
    req.angle_rad = r.angle_rad;
    req.self = r.self;
    req.critical = r.critical;
    req.params = py::reinterpret_borrow<py::dict>(params_);
    req.robots = states_array(r.robots);
    req.neighbors =
        py::array_t<int>(static_cast<py::ssize_t>(r.neighbors.size()), r.neighbors.data());
    const py::object answer = obj_.attr("plan")(req);
    const auto pair = py::cast<std::pair<double, double>>(answer);
    if (!std::isfinite(pair.first) || !std::isfinite(pair.second)) {
      throw py::value_error("planner " + name_ + ": plan() returned a non-finite value");
    }
    return {pair.first, pair.second};
  }

 private:
  py::object obj_;
  std::string name_;
  mutable py::object params_;  // the parameters as a dict, made once per run
  mutable const Params* params_key_ = nullptr;
};

/// A finished run: the numbers, arrays for paths, contacts and decisions, and its report.
struct PyResult {
  cli::LoadedScene scene;
  Params params;
  std::string planner;
  /// The strategy that ran (the one asked for, else the planner's own).
  Strategy strategy = Strategy::two;
  RunResult result;
  nlohmann::json report;
  /// The files the run read (the scene file, the network): no output may replace them.
  std::vector<NamedPath> inputs;
};

/// run()'s and Simulation()'s options, one value (multinav/__init__.py fills it by keyword).
struct PyRunOptions {
  /// None: the planner's own default (Planner::default_strategy).
  std::optional<int> strategy;
  std::string preset = "safe";
  py::object params = py::none();
  /// "box2d" (physics verification) or "analytic" (the planner-level model).
  std::string executor = "box2d";
  double path_every_s = 0.25;
  std::string net_path;
  cli::RunLimits limits;
};

/// What run() and Simulation() share: the scene, the parameters in force, the planner, options.
struct Prepared {
  cli::LoadedScene scene;
  Params params;
  Preset preset = Preset::safe;
  std::string planner_name;
  std::unique_ptr<Planner> planner;
  RunOptions options;
  std::vector<NamedPath> inputs;
};

std::unique_ptr<Planner> make_py_or_named_planner(const py::object& planner_arg,
                                                  const std::string& net_path, std::string& name) {
  if (planner_arg.is_none() || py::isinstance<py::str>(planner_arg)) {
    name = planner_arg.is_none() ? default_planner_name() : py::cast<std::string>(planner_arg);
    PlannerConfig config;
    config.net_path = net_path;
    return make_planner(name, config);
  }
  if (!py::hasattr(planner_arg, "plan")) {
    throw std::invalid_argument("planner: expected a name or an object with plan(request)");
  }
  name = py::hasattr(planner_arg, "name")
             ? py::cast<std::string>(py::str(planner_arg.attr("name")))
             : py::cast<std::string>(planner_arg.get_type().attr("__name__"));
  return std::make_unique<PyPlanner>(planner_arg, name);
}

/// Every check `multinav run` makes before a run (tools/admission.hpp), the budgets included.
Prepared prepare(const py::object& scene_arg, const py::object& planner_arg,
                 const PyRunOptions& o) {
  cli::check_strategy_and_path_every(o.strategy, o.path_every_s);
  if (o.executor != "box2d" && o.executor != "analytic") {
    throw cli::UsageError("executor " + o.executor + ": allowed values are box2d, analytic");
  }
  Prepared out;
  out.preset = cli::parse_preset_arg(o.preset);
  out.scene = to_scene(scene_arg);
  out.planner = make_py_or_named_planner(planner_arg, o.net_path, out.planner_name);
  out.params =
      cli::resolve_run_params(out.scene, out.preset, to_overrides(o.params), out.planner.get());
  cli::RunRequest request;
  request.path_every_s = o.path_every_s;
  request.report = true;  // every Result carries its report
  request.limits = o.limits;
  cli::admit_run(out.scene, out.params, request);
  if (!out.scene.path.empty()) out.inputs.push_back({"scene", out.scene.path});
  if (!o.net_path.empty()) out.inputs.push_back({"net", o.net_path});
  out.options.strategy = cli::run_strategy(o.strategy, *out.planner);
  out.options.box2d = o.executor == "box2d";
  out.options.path_every_s = o.path_every_s;
  return out;
}

/// Drops a planner without the GIL held (a PyPlanner's destructor takes it itself).
void drop_planner(std::unique_ptr<Planner>& planner) {
  py::gil_scoped_release release;
  planner.reset();
}

PyResult make_result(Prepared& p, RunResult result) {
  PyResult out{p.scene,           p.params, p.planner_name, p.options.strategy,
               std::move(result), {},       p.inputs};
  const ReportHeader header{p.planner_name, p.options.strategy, p.preset, /*timings=*/true};
  out.report = report_to_json(out.scene.scene, out.params, header, out.result);
  return out;
}

/// Python's signals while C++ runs: the stop request polled before every interval runs Python's
/// handlers (on the main thread), so Ctrl-C ends a run within one interval as KeyboardInterrupt.
struct SignalCheck {
  bool raised = false;
  bool operator()() {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) raised = true;  // the exception stays set for the caller
    return raised;
  }
};

PyResult run(const py::object& scene_arg, const py::object& planner_arg, const PyRunOptions& o) {
  Prepared p = prepare(scene_arg, planner_arg, o);
  SignalCheck signals;
  p.options.stop = [&signals] { return signals(); };
  RunResult result;
  {
    py::gil_scoped_release release;  // C++ runs; a Python planner takes the GIL per call
    result = run_scene(p.scene.scene, p.params, *p.planner, p.options);
  }
  if (signals.raised) {
    drop_planner(p.planner);
    throw py::error_already_set();  // KeyboardInterrupt, or what a signal handler raised
  }
  drop_planner(p.planner);
  return make_result(p, std::move(result));
}

/// The step API: one interval per step(), state readable in between. One call at a time: step()
/// releases the GIL, so a second call (from this Simulation's own Python planner, or from another
/// thread) would touch a run in the middle of an interval; it raises RuntimeError instead.
class PySimulation {
 public:
  explicit PySimulation(Prepared p)
      : p_(std::move(p)),
        sim_(std::make_unique<Simulation>(p_.scene.scene, p_.params, *p_.planner, p_.options)) {}
  ~PySimulation() {
    sim_.reset();
    drop_planner(p_.planner);
  }

  /// Marks a call under way for its lifetime; throws if another one is.
  class Call {
   public:
    Call(PySimulation& s, const char* what) : s_(s) {
      const char* busy = nullptr;
      if (!s_.busy_.compare_exchange_strong(busy, what)) {
        throw std::runtime_error(std::string("Simulation.") + what + ": called while Simulation." +
                                 busy +
                                 " is under way (from this Simulation's own planner, or from "
                                 "another thread); a Simulation takes one call at a time");
      }
      if (!s_.failed_.empty()) {
        s_.busy_ = nullptr;
        throw std::runtime_error(std::string("Simulation.") + what + ": an earlier step failed (" +
                                 s_.failed_ + "); start a new Simulation");
      }
    }
    ~Call() { s_.busy_ = nullptr; }
    Call(const Call&) = delete;
    Call& operator=(const Call&) = delete;

   private:
    PySimulation& s_;
  };

  bool done(const char* what) {
    Call call(*this, what);
    return !sim_ || sim_->done();
  }
  void step() {
    Call call(*this, "step()");
    if (!sim_) throw std::invalid_argument("Simulation: finished");
    try {
      py::gil_scoped_release release;
      sim_->step();
    } catch (const std::exception& e) {
      failed_ = e.what();  // the interval is half done: its state is no run's
      throw;
    }
  }
  /// `read` applied to the simulation, as one call.
  template <typename F>
  auto read(const char* what, F&& reader) {
    Call call(*this, what);
    if (!sim_) throw std::invalid_argument("Simulation: finished");
    return reader(*sim_);
  }
  PyResult finish() {
    Call call(*this, "finish()");
    if (!sim_) throw std::invalid_argument("Simulation: finished");
    RunResult result = sim_->finish();
    sim_.reset();
    return make_result(p_, std::move(result));
  }

 private:
  Prepared p_;
  std::unique_ptr<Simulation> sim_;
  std::atomic<const char*> busy_{nullptr};
  std::string failed_;
};

py::array_t<double> path_array(const RobotResult& r) {
  const auto n = static_cast<py::ssize_t>(r.path.size());
  py::array_t<double> a({n, py::ssize_t{4}});
  auto m = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const PathSample& s = r.path[static_cast<std::size_t>(i)];
    m(i, 0) = s.t;
    m(i, 1) = s.x;
    m(i, 2) = s.y;
    m(i, 3) = s.heading_deg;
  }
  return a;
}

void plot(const PyResult& r, const std::string& png, const std::string& svg, const std::string& pdf,
          int size) {
  if (png.empty() && svg.empty() && pdf.empty()) {
    throw cli::UsageError("plot: give png, svg or pdf");
  }
  if (size != 0) render::check_size(size);
  cli::FileRequest files;
  files.inputs = r.inputs;
  if (!png.empty()) files.outputs.push_back({"png", png});
  if (!svg.empty()) files.outputs.push_back({"svg", svg});
  if (!pdf.empty()) files.outputs.push_back({"pdf", pdf});
  cli::admit_files(files);
  py::gil_scoped_release release;
  const render::ReportView view = render::parse_report(r.report, r.scene.source);
  render::PlotOptions options;
  options.size = size;
  // All of them or none, as `multinav render` writes them.
  StagedOutputs staged;
  try {
    render::write_path_plot(view, options, cli::stage_plots(staged, {png, svg, pdf}));
    staged.commit();
  } catch (const FileError& e) {
    throw FileError(staged.translate(e.what()));
  }
}

void save_report(const PyResult& r, const std::string& path) {
  cli::admit_files({{{"save_report", path}}, r.inputs, ""});
  write_file_atomic(path, report_text(r.report));
}

/// ValueError with the message as the command line prints it, whatever bytes it holds (a scene's
/// invalid UTF-8 is shown escaped, not dropped with the whole message).
void translate_input_errors(std::exception_ptr error) {
  try {
    if (error) std::rethrow_exception(error);
  } catch (const std::invalid_argument& e) {
    const std::string text = e.what();
    PyObject* message =
        PyUnicode_DecodeUTF8(text.data(), static_cast<Py_ssize_t>(text.size()), "backslashreplace");
    PyErr_SetObject(PyExc_ValueError, message);
    Py_XDECREF(message);
  }
}

/// A source name for messages: no NUL byte, which would cut every message at it.
std::string checked_source(const std::string& source) {
  if (source.find('\0') != std::string::npos) {
    throw std::invalid_argument("parse_scene: the source name contains a NUL byte");
  }
  return source;
}

}  // namespace
}  // namespace multinav::python

using namespace multinav;
using namespace multinav::python;

PYBIND11_MODULE(_multinav, m) {
  m.doc() = "multinav: coordinated motion planning of many wheeled robots (native part)";
  // Bad input throws InputError, an std::invalid_argument, which pybind11 raises as ValueError.
  py::register_exception_translator(&translate_input_errors);
  PYBIND11_NUMPY_DTYPE(ContactRecord, t, a, b, x, y);
  PYBIND11_NUMPY_DTYPE(DecisionRecord, interval, round, robot, critical, distance_m, angle_rad,
                       deviation_rad, accel, role);
  // The role names (a decision's role code is its index) and the robots' colours of the path plot
  // and the viewer ("#rrggbb", for matplotlib), from their one C++ definition.
  py::tuple roles(kRoleNames.size());
  for (std::size_t i = 0; i < kRoleNames.size(); ++i) roles[i] = std::string(kRoleNames[i]);
  m.attr("ROLES") = roles;
  py::tuple palette(render::kPaletteSize);
  for (std::size_t i = 0; i < render::kPaletteSize; ++i) {
    palette[i] = render::css_hex(render::kRobotPaletteHex[i]);
  }
  m.attr("ROBOT_PALETTE") = palette;

  py::class_<cli::LoadedScene>(m, "Scene",
                               "A scene: arena, robots' starts, goals and own models, params.")
      .def_property_readonly("name", [](const cli::LoadedScene& s) { return s.scene.name; })
      .def_property_readonly("source", [](const cli::LoadedScene& s) { return s.source; })
      .def_property_readonly("arena",
                             [](const cli::LoadedScene& s) {
                               return std::make_pair(s.scene.arena_w, s.scene.arena_h);
                             })
      .def_property_readonly("ids",
                             [](const cli::LoadedScene& s) {
                               std::vector<int> ids;
                               for (const RobotSpec& r : s.scene.robots) ids.push_back(r.id);
                               return ids;
                             })
      .def_property_readonly(
          "starts",
          [](const cli::LoadedScene& s) {
            py::array_t<double> a(
                {static_cast<py::ssize_t>(s.scene.robots.size()), py::ssize_t{2}});
            auto v = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < s.scene.robots.size(); ++i) {
              v(i, 0) = s.scene.robots[i].start.x();
              v(i, 1) = s.scene.robots[i].start.y();
            }
            return a;
          })
      .def_property_readonly(
          "goals",
          [](const cli::LoadedScene& s) {
            py::array_t<double> a(
                {static_cast<py::ssize_t>(s.scene.robots.size()), py::ssize_t{2}});
            auto v = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < s.scene.robots.size(); ++i) {
              v(i, 0) = s.scene.robots[i].goal.x();
              v(i, 1) = s.scene.robots[i].goal.y();
            }
            return a;
          })
      .def_property_readonly(
          "robots", [](const cli::LoadedScene& s) { return scene_robots(s.scene); },
          "Dicts: id, start, goal, heading_deg, speed and the model fields the robot sets (None: "
          "the parameters').")
      .def(
          "models",
          [](const cli::LoadedScene& s, const std::string& preset, const py::object& params) {
            const Params in_force =
                cli::resolve_run_params(s, cli::parse_preset_arg(preset), to_overrides(params));
            py::list out;
            for (const RobotModel& model : robot_models(s.scene, in_force, s.source)) {
              py::dict d;
              put_model(d, model);
              out.append(d);
            }
            return out;
          },
          py::arg("preset") = "safe", py::arg("params") = py::none(),
          "Every robot's model in force (dicts of radius_m, v_max, a_min, a_max, b_max).")
      .def("with_robot_model", &with_robot_model, py::arg("id"), py::arg("preset") = "safe",
           "A new scene with robot `id`'s model fields set by keyword (None: the parameters'), "
           "checked as the scene file with those keys would be.")
      .def("__len__", [](const cli::LoadedScene& s) { return s.scene.robots.size(); })
      .def("to_json", [](const cli::LoadedScene& s) { return format_scene(s.scene); })
      .def("save", [](const cli::LoadedScene& s,
                      const std::string& path) { write_file_atomic(path, format_scene(s.scene)); })
      .def("__repr__", [](const cli::LoadedScene& s) {
        return "<multinav.Scene " + s.scene.name + ": " + std::to_string(s.scene.robots.size()) +
               " robots>";
      });

  m.def(
      "load_scene", [](const py::object& arg) { return to_scene(arg); }, py::arg("path_or_name"));
  m.def(
      "parse_scene",
      [](const std::string& text, const std::string& source) {
        return cli::LoadedScene{parse_scene(text, checked_source(source)), source, ""};
      },
      py::arg("text"), py::arg("source") = "<string>");
  m.def(
      "random_scene",
      [](int robots, std::uint64_t seed, double arena_w, double arena_h,
         const std::string& preset) {
        RandomSceneDef def;
        def.robots = robots;
        def.seed = seed;
        def.arena_w = arena_w;
        def.arena_h = arena_h;
        Scene s = random_scene(def, preset_params(cli::parse_preset_arg(preset)));
        return cli::LoadedScene{s,
                                "random scene (" + std::to_string(robots) + " robots, seed " +
                                    std::to_string(seed) + ")",
                                ""};
      },
      py::arg("robots"), py::arg("seed"), py::arg("arena_w") = 19.95, py::arg("arena_h") = 19.95,
      py::arg("preset") = "safe");
  m.def(
      "circle_scene",
      [](int robots, const std::string& preset) {
        Scene s = circle_scene(robots, 0.0, preset_params(cli::parse_preset_arg(preset)));
        return cli::LoadedScene{s, s.name, ""};
      },
      py::arg("robots"), py::arg("preset") = "safe");
  m.def("builtin_scenes", &builtin_scene_names);
  m.def("planners", &planner_names);
  m.def(
      "check_scene",
      [](const py::object& scene, const std::string& preset, const py::object& params) {
        const cli::LoadedScene s = to_scene(scene);
        return from_json(params_to_json(
            cli::resolve_run_params(s, cli::parse_preset_arg(preset), to_overrides(params))));
      },
      py::arg("scene"), py::arg("preset") = "safe", py::arg("params") = py::none());

  py::class_<PyRequest>(m, "PlanRequest", "What a planner is asked (see planners/planner.hpp).")
      .def_readonly("distance_m", &PyRequest::distance_m)
      .def_readonly("angle_rad", &PyRequest::angle_rad)
      .def_readonly("self", &PyRequest::self)
      .def_readonly("critical", &PyRequest::critical)
      .def_readonly("robots", &PyRequest::robots)
      .def_readonly("neighbors", &PyRequest::neighbors)
      .def_readonly("params", &PyRequest::params);

  py::tuple state_columns(kColumnCount);
  py::ssize_t column = 0;
  for (const StateColumn& c : kStateColumns) state_columns[column++] = c.name;
  for (const RobotModelField& f : kRobotModelFields) {
    state_columns[column++] = py::str(f.name.data(), f.name.size());
  }
  m.attr("STATE_COLUMNS") = state_columns;

  py::class_<PyRunOptions>(m, "_RunOptions", "run()'s and Simulation()'s options.")
      .def(py::init<>())
      .def_readwrite("strategy", &PyRunOptions::strategy)
      .def_readwrite("preset", &PyRunOptions::preset)
      .def_readwrite("params", &PyRunOptions::params)
      .def_readwrite("executor", &PyRunOptions::executor)
      .def_readwrite("path_every_s", &PyRunOptions::path_every_s)
      .def_readwrite("net_path", &PyRunOptions::net_path)
      .def_property(
          "max_memory_bytes", [](const PyRunOptions& o) { return o.limits.max_memory_bytes; },
          [](PyRunOptions& o, std::uint64_t v) { o.limits.max_memory_bytes = v; })
      .def_property(
          "max_physics_steps", [](const PyRunOptions& o) { return o.limits.max_physics_steps; },
          [](PyRunOptions& o, std::uint64_t v) { o.limits.max_physics_steps = v; });

  m.def("_run", &run, py::arg("scene"), py::arg("planner"), py::arg("options"));

  py::class_<PyResult>(m, "_Result")
      .def_property_readonly("planner", [](const PyResult& r) { return r.planner; })
      .def_property_readonly("strategy",
                             [](const PyResult& r) { return static_cast<int>(r.strategy); })
      .def_property_readonly("scene", [](const PyResult& r) { return r.scene; })
      .def_property_readonly(
          "summary",
          [](const PyResult& r) {
            py::dict d;
            for (const ResultField& field : result_fields()) {
              if (!field.has(kInReport)) continue;
              const py::str name(field.name.data(), field.name.size());
              std::visit(
                  [&](const auto& v) {
                    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, nlohmann::json>) {
                      d[name] = from_json(v);  // a list of dicts, as in the report
                    } else {
                      d[name] = v;
                    }
                  },
                  result_value(field, r.result));
            }
            return d;
          })
      .def_property_readonly("robots",
                             [](const PyResult& r) {
                               py::list out;
                               for (const RobotResult& x : r.result.robots) {
                                 py::dict d;
                                 d["id"] = x.id;
                                 d["reached"] = x.reached;
                                 d["travel_time_s"] = x.travel_time_s;
                                 d["straight_line_time_s"] = x.straight_line_time_s;
                                 d["intervals"] = x.intervals;
                                 d["violations"] = x.violations;
                                 put_model(d, x.model);
                                 d["path"] = path_array(x);
                                 out.append(d);
                               }
                               return out;
                             })
      .def_property_readonly("contacts",
                             [](const PyResult& r) { return contacts_array(r.result.contacts); })
      .def_property_readonly("decisions",
                             [](const PyResult& r) { return decisions_array(r.result.decisions); })
      .def("report_json", [](const PyResult& r) { return report_text(r.report); })
      .def("save_report", &save_report)
      .def("plot", &plot, py::arg("png") = "", py::arg("svg") = "", py::arg("pdf") = "",
           py::arg("size") = 0);

  m.def(
      "_simulation",
      [](const py::object& scene, const py::object& planner, const PyRunOptions& options) {
        return std::make_unique<PySimulation>(prepare(scene, planner, options));
      },
      py::arg("scene"), py::arg("planner"), py::arg("options"));

  py::class_<PySimulation>(m, "_Simulation")
      .def_property_readonly("done", [](PySimulation& s) { return s.done("done"); })
      .def("step", &PySimulation::step)
      .def_property_readonly(
          "time_s",
          [](PySimulation& s) { return s.read("time_s", [](auto& x) { return x.time_s(); }); })
      .def_property_readonly("intervals_run",
                             [](PySimulation& s) {
                               return s.read("intervals_run",
                                             [](auto& x) { return x.intervals_run(); });
                             })
      .def_property_readonly("states",
                             [](PySimulation& s) {
                               return s.read("states",
                                             [](auto& x) { return states_array(x.robots()); });
                             })
      .def_property_readonly(
          "decisions",
          [](PySimulation& s) {
            return s.read("decisions", [](auto& x) { return decisions_array(x.decisions()); });
          })
      .def_property_readonly("contacts",
                             [](PySimulation& s) {
                               return s.read("contacts",
                                             [](auto& x) { return contacts_array(x.contacts()); });
                             })
      .def("finish", &PySimulation::finish);
}
