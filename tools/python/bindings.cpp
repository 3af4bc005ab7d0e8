// The Python module multinav._multinav (pybind11): scenes, runs, Python planners and rendering, on
// the same functions as the `multinav` command line, so results and error messages are the same.
// The pure-Python package around it (tools/python/multinav/__init__.py) is the documented API.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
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

using Overrides = std::vector<std::pair<std::string, nlohmann::json>>;

nlohmann::json to_json(const py::handle& value) {
  const auto dumps = py::module_::import("json").attr("dumps");
  return nlohmann::json::parse(py::cast<std::string>(dumps(value)));
}

py::object from_json(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

Overrides to_overrides(const py::object& params) {
  Overrides out;
  if (params.is_none()) return out;
  for (const auto& [key, value] : py::cast<py::dict>(params)) {
    out.emplace_back(py::cast<std::string>(key), to_json(value));
  }
  return out;
}

/// A scene given as a Scene object, or a path / built-in name (as `multinav run SCENE`).
cli::LoadedScene to_scene(const py::object& scene) {
  if (py::isinstance<cli::LoadedScene>(scene)) return py::cast<cli::LoadedScene>(scene);
  return cli::load_scene_arg(py::cast<std::string>(py::str(scene)));
}

py::array_t<double> states_array(std::span<const RobotView> robots) {
  const auto n = static_cast<py::ssize_t>(robots.size());
  py::array_t<double> a({n, py::ssize_t{8}});
  auto m = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const RobotView& v = robots[static_cast<std::size_t>(i)];
    const double row[8] = {double(v.id), v.state.p.x(), v.state.p.y(), v.state.heading,
                           v.state.v,    v.goal.x(),    v.goal.y(),    double(int(v.phase))};
    for (int k = 0; k < 8; ++k) m(i, k) = row[k];
  }
  return a;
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
  /// One row per robot: id, x, y, heading_rad, v, goal_x, goal_y, phase (0 moving, 1 approach, 2
  /// parked).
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
  RunResult result;
  nlohmann::json report;
};

/// What run() and Simulation() share: the scene, the parameters in force, the planner, options.
struct Prepared {
  cli::LoadedScene scene;
  Params params;
  Preset preset = Preset::safe;
  std::string planner_name;
  std::unique_ptr<Planner> planner;
  RunOptions options;
};

Prepared prepare(const py::object& scene_arg, const py::object& planner_arg, int strategy,
                 const std::string& preset_name, const py::object& params, bool box2d,
                 double path_every_s, const std::string& net_path) {
  cli::check_strategy_and_path_every(strategy, path_every_s);
  Prepared out;
  out.preset = cli::parse_preset_arg(preset_name);
  out.scene = to_scene(scene_arg);
  out.params = cli::resolve_run_params(out.scene, out.preset, to_overrides(params));
  if (planner_arg.is_none() || py::isinstance<py::str>(planner_arg)) {
    out.planner_name =
        planner_arg.is_none() ? default_planner_name() : py::cast<std::string>(planner_arg);
    PlannerConfig config;
    config.net_path = net_path;
    out.planner = make_planner(out.planner_name, config);
  } else {
    if (!py::hasattr(planner_arg, "plan")) {
      throw std::invalid_argument("planner: expected a name or an object with plan(request)");
    }
    out.planner_name = py::hasattr(planner_arg, "name")
                           ? py::cast<std::string>(py::str(planner_arg.attr("name")))
                           : py::cast<std::string>(planner_arg.get_type().attr("__name__"));
    out.planner = std::make_unique<PyPlanner>(planner_arg, out.planner_name);
  }
  out.options.strategy = strategy == 1 ? Strategy::one : Strategy::two;
  out.options.box2d = box2d;
  out.options.path_every_s = path_every_s;
  return out;
}

/// Drops a planner without the GIL held (a PyPlanner's destructor takes it itself).
void drop_planner(std::unique_ptr<Planner>& planner) {
  py::gil_scoped_release release;
  planner.reset();
}

PyResult make_result(Prepared& p, RunResult result) {
  PyResult out{p.scene, p.params, p.planner_name, std::move(result), {}};
  const ReportHeader header{p.planner_name, p.options.strategy, p.preset, /*timings=*/true};
  out.report = report_to_json(out.scene.scene, out.params, header, out.result);
  return out;
}

PyResult run(const py::object& scene_arg, const py::object& planner_arg, int strategy,
             const std::string& preset_name, const py::object& params, bool box2d,
             double path_every_s, const std::string& net_path) {
  Prepared p =
      prepare(scene_arg, planner_arg, strategy, preset_name, params, box2d, path_every_s, net_path);
  RunResult result;
  {
    py::gil_scoped_release release;  // C++ runs; a Python planner takes the GIL per call
    result = run_scene(p.scene.scene, p.params, *p.planner, p.options);
  }
  drop_planner(p.planner);
  return make_result(p, std::move(result));
}

/// The step API: one interval per step(), state readable in between.
class PySimulation {
 public:
  explicit PySimulation(Prepared p)
      : p_(std::move(p)),
        sim_(std::make_unique<Simulation>(p_.scene.scene, p_.params, *p_.planner, p_.options)) {}
  ~PySimulation() {
    sim_.reset();
    drop_planner(p_.planner);
  }
  bool done() const { return !sim_ || sim_->done(); }
  void step() {
    if (!sim_) throw std::invalid_argument("Simulation: finished");
    py::gil_scoped_release release;
    sim_->step();
  }
  const Simulation& sim() const {
    if (!sim_) throw std::invalid_argument("Simulation: finished");
    return *sim_;
  }
  PyResult finish() {
    if (!sim_) throw std::invalid_argument("Simulation: finished");
    RunResult result = sim_->finish();
    sim_.reset();
    return make_result(p_, std::move(result));
  }
  const Prepared& prepared() const { return p_; }

 private:
  Prepared p_;
  std::unique_ptr<Simulation> sim_;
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
  for (const std::string* p : {&png, &svg, &pdf}) {
    if (!p->empty()) check_writable(*p);
  }
  py::gil_scoped_release release;
  const render::ReportView view = render::parse_report(r.report, r.scene.source);
  render::PlotOptions options;
  options.size = size;
  render::write_path_plot(view, options, render::PlotOutputs{png, svg, pdf});
}

}  // namespace
}  // namespace multinav::python

using namespace multinav;
using namespace multinav::python;

PYBIND11_MODULE(_multinav, m) {
  m.doc() = "multinav: coordinated motion planning of many wheeled robots (native part)";
  // Bad input throws InputError, an std::invalid_argument, which pybind11 raises as ValueError.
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

  py::class_<cli::LoadedScene>(m, "Scene", "A scene: arena, robots' starts and goals, params.")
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
        return cli::LoadedScene{parse_scene(text, source), source};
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
        return cli::LoadedScene{s, "random scene (" + std::to_string(robots) + " robots, seed " +
                                       std::to_string(seed) + ")"};
      },
      py::arg("robots"), py::arg("seed"), py::arg("arena_w") = 19.95, py::arg("arena_h") = 19.95,
      py::arg("preset") = "safe");
  m.def(
      "circle_scene",
      [](int robots, const std::string& preset) {
        Scene s = circle_scene(robots, 0.0, preset_params(cli::parse_preset_arg(preset)));
        return cli::LoadedScene{s, s.name};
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

  m.def("_run", &run, py::arg("scene"), py::arg("planner"), py::arg("strategy"), py::arg("preset"),
        py::arg("params"), py::arg("box2d"), py::arg("path_every"), py::arg("net"));

  py::class_<PyResult>(m, "_Result")
      .def_property_readonly("planner", [](const PyResult& r) { return r.planner; })
      .def_property_readonly("scene", [](const PyResult& r) { return r.scene; })
      .def_property_readonly(
          "summary",
          [](const PyResult& r) {
            py::dict d;
            for (const ResultField& field : result_fields()) {
              if (!field.has(kInReport)) continue;
              std::visit([&](auto v) { d[py::str(field.name.data(), field.name.size())] = v; },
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
      .def("save_report",
           [](const PyResult& r, const std::string& path) {
             write_file_atomic(path, report_text(r.report));
           })
      .def("plot", &plot, py::arg("png") = "", py::arg("svg") = "", py::arg("pdf") = "",
           py::arg("size") = 0);

  m.def(
      "_simulation",
      [](const py::object& scene, const py::object& planner, int strategy,
         const std::string& preset, const py::object& params, bool box2d, double path_every,
         const std::string& net) {
        return std::make_unique<PySimulation>(
            prepare(scene, planner, strategy, preset, params, box2d, path_every, net));
      },
      py::arg("scene"), py::arg("planner"), py::arg("strategy"), py::arg("preset"),
      py::arg("params"), py::arg("box2d"), py::arg("path_every"), py::arg("net"));

  py::class_<PySimulation>(m, "_Simulation")
      .def_property_readonly("done", &PySimulation::done)
      .def("step", &PySimulation::step)
      .def_property_readonly("time_s", [](const PySimulation& s) { return s.sim().time_s(); })
      .def_property_readonly("intervals_run",
                             [](const PySimulation& s) { return s.sim().intervals_run(); })
      .def_property_readonly("states",
                             [](const PySimulation& s) { return states_array(s.sim().robots()); })
      .def_property_readonly(
          "decisions", [](const PySimulation& s) { return decisions_array(s.sim().decisions()); })
      .def_property_readonly(
          "contacts", [](const PySimulation& s) { return contacts_array(s.sim().contacts()); })
      .def("finish", &PySimulation::finish);
}
