// render_bench: timing table for the render speed targets (1600 px path plot of an 8-robot run in
// under 0.5 s; 1024 px frames at >= 20 per second including PNG encoding). Uses a synthetic
// 8-robot report so it needs no run engine. Prints median and min of several repetitions.
//   render_bench [repetitions]
//   render_bench --write-report FILE   (the synthetic report, to try `multinav render` on)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "render/drawings.hpp"
#include "render/rasterizer.hpp"
#include "render/render.hpp"

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

/// Eight robots crossing a 19.95 m arena through its centre, with a sideways bend, like the
/// paper's scenarios; 0.25 s samples, decisions every interval, two contacts.
json synthetic_report(int robots) {
  json r;
  r["format"] = "multinav-report/1";
  r["scene"] = "bench-circle";
  r["arena"] = {19.95, 19.95};
  r["planner"] = "pfm";
  r["strategy"] = 2;
  r["preset"] = "safe";
  r["params"] = {{"dt_s", 2.0}, {"d_min_m", 3.2}, {"radius_m", 0.5}};
  r["collision_free"] = false;
  r["all_reached"] = true;
  r["total_travel_time_s"] = nullptr;
  r["min_clearance_m"] = 0.9;
  double end = 0;
  json list = json::array();
  for (int i = 0; i < robots; ++i) {
    const double a = 2 * M_PI * i / robots;
    const double sx = 9.975 + 8 * std::cos(a), sy = 9.975 + 8 * std::sin(a);
    const double gx = 9.975 - 8 * std::cos(a), gy = 9.975 - 8 * std::sin(a);
    const double len = std::hypot(gx - sx, gy - sy), speed = 0.3, T = len / speed + 3 * i;
    json path = json::array();
    for (double t = 0; t <= T + 1e-9; t += 0.25) {
      const double f = t / T;
      const double side = 2.5 * std::sin(M_PI * f);
      const double x = sx + (gx - sx) * f - side * std::sin(a),
                   y = sy + (gy - sy) * f + side * std::cos(a);
      path.push_back({t, x, y, 180.0 + a * 180 / M_PI});
    }
    end = std::max(end, T);
    list.push_back({{"id", i + 1},
                    {"start", {sx, sy}},
                    {"goal", {gx, gy}},
                    {"reached", true},
                    {"travel_time_s", T},
                    {"straight_line_time_s", len / speed},
                    {"path", path}});
  }
  r["robots"] = list;
  r["end_time_s"] = end;
  r["contacts"] = json::array({{{"t", 30.0}, {"a", 1}, {"b", 2}, {"point", {9.0, 9.0}}},
                               {{"t", 40.0}, {"a", 3}, {"b", "wall"}, {"point", {0.0, 4.0}}}});
  json decisions = json::array();
  for (int k = 0; k * 2.0 < end; ++k) {
    for (int i = 0; i < robots; ++i) {
      decisions.push_back({{"interval", k},
                           {"round", 0},
                           {"robot", i + 1},
                           {"critical", (i + 1) % robots + 1},
                           {"distance_m", 3.0},
                           {"angle_deg", 0.0},
                           {"deviation_deg", 0.0},
                           {"accel", 0.01},
                           {"role", i % 2 ? "partial" : "zero"}});
    }
  }
  r["decisions"] = decisions;
  return r;
}

struct Row {
  std::string what;
  double median_ms, min_ms;
  std::string note;
};

Row time(const std::string& what, int reps, const std::function<void()>& fn, double per = 1.0,
         const std::string& unit = "") {
  std::vector<double> ms;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = Clock::now();
    fn();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / per);
  }
  std::sort(ms.begin(), ms.end());
  std::string note;
  if (!unit.empty()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f %s", 1000.0 / ms[ms.size() / 2], unit.c_str());
    note = buf;
  }
  return {what, ms[ms.size() / 2], ms.front(), note};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace multinav::render;
  if (argc == 3 && std::string(argv[1]) == "--write-report") {
    // The synthetic report, to try the CLI on: render_bench --write-report bench.json
    std::FILE* f = std::fopen(argv[2], "w");
    if (!f) return 2;
    std::fputs(synthetic_report(8).dump(1).c_str(), f);
    return std::fclose(f) == 0 ? 0 : 2;
  }
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  const ReportView report = parse_report(synthetic_report(8), "synthetic");
  const Font font;
  Rasterizer raster;
  std::vector<Row> rows;

  const DisplayList plot = build_path_plot(report, 1600, font);
  rows.push_back(time("path plot 1600: build display list", reps,
                      [&] { (void)build_path_plot(report, 1600, font); }));
  raster.draw(plot, font);  // warm-up: context, framebuffer, atlas, shader compilation
  Image img;
  rows.push_back(time("path plot 1600: rasterize (2x supersampled)", reps,
                      [&] { (void)raster.draw(plot, font, 2); }));
  rows.push_back(time("path plot 1600: rasterize", reps, [&] { img = raster.draw(plot, font); }));
  rows.push_back(time("path plot 1600: PNG encode", reps, [&] { (void)encode_png(img); }));
  rows.push_back(time("OSMesa context creation", reps, [&] { Rasterizer r; }));
  rows.push_back(time("path plot 1600: SVG", reps, [&] { (void)to_svg(plot); }));
  rows.push_back(time("path plot 1600: total, fresh context", reps, [&] {
    const DisplayList dl = build_path_plot(report, 1600, font);
    Rasterizer r;
    (void)encode_png(r.draw(dl, font));
  }));

  const int frames = 40;
  const double fps = 10;
  raster.draw(build_frame(report, 1024, font, 0.0), font);
  rows.push_back(time(
      "frames 1024: build + rasterize + PNG (per frame)", std::max(3, reps / 2),
      [&] {
        for (int k = 0; k < frames; ++k) {
          (void)encode_png(raster.draw(build_frame(report, 1024, font, 20 + k / fps, 1.0), font));
        }
      },
      frames, "frames/s"));
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("render_bench_" + std::to_string(::getpid())))
          .string();
  std::filesystem::create_directories(dir);
  FrameOptions fo;
  fo.fps = 10;
  ReportView short_run = report;
  short_run.end_time_s = 3.9;  // 40 frames
  rows.push_back(time(
      "frames 1024: write_frames to PNG files (per frame)", std::max(3, reps / 2),
      [&] { write_frames(short_run, fo, dir, ""); }, frames, "frames/s"));
  std::filesystem::remove_all(dir);
  rows.push_back(time(
      "frames 1024: build + rasterize only (per frame)", std::max(3, reps / 2),
      [&] {
        for (int k = 0; k < frames; ++k) {
          (void)raster.draw(build_frame(report, 1024, font, 20 + k / fps, 1.0), font);
        }
      },
      frames, "frames/s"));

  std::printf("%-52s %10s %10s  %s\n", "operation", "median ms", "min ms", "");
  for (const Row& r : rows) {
    std::printf("%-52s %10.1f %10.1f  %s\n", r.what.c_str(), r.median_ms, r.min_ms, r.note.c_str());
  }
  std::printf("(%d repetitions; frames: %d per repetition)\n", reps, frames);
  return 0;
}
