// The bodies of the libFuzzer targets, shared with fuzz_regressions_test so that every committed
// crashing input (tests/fuzz/regressions/) is replayed by the ordinary test suite, with any
// compiler. A body returns normally for accepted and for rejected input; anything else (a crash, a
// sanitizer report, an exception of an unexpected type, a broken round trip) is a finding.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "coordination/studies/training.hpp"
#include "planners/nn_file.hpp"
#include "render/render.hpp"
#include "scenes/scene.hpp"

namespace multinav::fuzz {

/// A broken invariant: abort, so that libFuzzer keeps the input as a crash.
[[noreturn]] inline void finding(const char* what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what);
  std::abort();
}

/// Scene text -> parse, resolve the parameters, validate; an accepted scene must survive
/// format_scene -> parse_scene unchanged. Bad input may only throw SceneError.
inline void scene_one(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Scene scene = parse_scene(text, "fuzz.json");
    for (Preset preset : {Preset::safe, Preset::paper}) {
      const Params params = resolve_params(scene, preset, "fuzz.json");
      validate_scene(scene, params, "fuzz.json");
    }
    const std::string formatted = format_scene(scene);
    const Scene again = parse_scene(formatted, "formatted.json");
    if (format_scene(again) != formatted) finding("format_scene/parse_scene round trip differs");
  } catch (const SceneError&) {
    // rejected with a message: fine
  }
}

/// Network file text -> parse and validate; an accepted file must format to a file that parses
/// back to the same text. Bad input may only throw std::invalid_argument.
inline void network_one(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const NetworkFile file = parse_network_file(text, "fuzz.json");
    const std::string formatted = format_network_file(file);
    const NetworkFile again = parse_network_file(formatted, "formatted.json");
    if (format_network_file(again) != formatted) finding("network file round trip differs");
  } catch (const std::invalid_argument&) {
    // rejected with a message: fine
  }
}

/// Report text -> JSON -> parse_report, as `multinav render` reads it; an accepted report must give
/// finite sample positions at any time and a frame count. Bad input may only throw nlohmann's
/// exceptions (turned into ReportError by load_report) or ReportError.
inline void report_one(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    return;
  }
  try {
    const render::ReportView view = render::parse_report(j, "fuzz.json");
    for (const render::RobotReportView& robot : view.robots) {
      // The viewer stores times (up to 1e6 units a second) and headings (hundredths of a
      // degree) as 64-bit integers: an accepted value must fit (a heading of 1e17 deg did not).
      for (const render::PathSampleView& s : robot.path) {
        if (!(std::abs(s.t_s) * 1e6 < 9e18) || !(std::abs(s.heading_deg) * 1e2 < 9e18)) {
          finding("an accepted time or heading overflows the viewer's integers");
        }
      }
      for (double t : {-1.0, 0.0, 0.5 * view.end_time_s, view.end_time_s, 1e300}) {
        const render::PathSampleView s = render::sample_at(robot, t);
        if (!std::isfinite(s.pos.x()) || !std::isfinite(s.pos.y())) {
          finding("sample_at gave a non-finite position");
        }
      }
    }
  } catch (const render::ReportError&) {
    // rejected with a message: fine
  }
}

/// Checkpoint text -> parse_checkpoint; an accepted checkpoint must format to a file that parses
/// back to the same text. Bad input may only throw std::invalid_argument.
inline void checkpoint_one(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Checkpoint ck = parse_checkpoint(text, "fuzz.json");
    const std::string formatted = format_checkpoint(ck);
    const Checkpoint again = parse_checkpoint(formatted, "formatted.json");
    if (format_checkpoint(again) != formatted) finding("checkpoint round trip differs");
  } catch (const std::invalid_argument&) {
    // rejected with a message: fine
  }
}

/// Training curve CSV -> parse_training_csv, as `multinav render-training` reads it; accepted rows
/// must be finite. Bad input may only throw render::RenderError.
inline void curve_one(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const render::TrainingCurve curve = render::parse_training_csv(text, "fuzz.csv");
    for (const render::TrainingRow& row : curve.rows) {
      if (!std::isfinite(row.best_fitness) || !std::isfinite(row.mean_fitness)) {
        finding("a curve row is not finite");
      }
    }
  } catch (const render::RenderError&) {
    // rejected with a message: fine
  }
}

}  // namespace multinav::fuzz
