// Training curves: strict CSV parsing and the convergence plot (best and mean fitness per
// generation, log y when the values span more than two decades).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>

#include "render/drawings.hpp"
#include "render/marks.hpp"
#include "render/rasterizer.hpp"
#include "scenes/foundation/file_io.hpp"

namespace multinav::render {
namespace {

constexpr const char* kHeader = "generation,best_fitness,mean_fitness";
constexpr Rgba kInk{30, 30, 30, 255};
constexpr Rgba kGrey{90, 90, 90, 255};
constexpr Rgba kGridGrey{225, 225, 225, 255};

std::string line_field(std::size_t line) {
  return "line " + std::to_string(line);
}

// The JSON readers' field and wording (json_input.hpp), with the line as the field.
[[noreturn]] void csv_fail(const std::string& source, std::size_t line, const std::string& what) {
  throw RenderError(source, line_field(line), what);
}

double parse_double(std::string_view f, const std::string& source, std::size_t line,
                    const char* name) {
  double v = 0;
  const auto res = std::from_chars(f.data(), f.data() + f.size(), v);
  const std::string field = line_field(line) + ": " + name;
  if (f.empty() || res.ec != std::errc() || res.ptr != f.data() + f.size()) {
    throw RenderError(source, field, "expected a number, got \"" + std::string(f) + "\"");
  }
  if (!std::isfinite(v)) throw RenderError(source, field, "expected a finite number");
  return v;
}

/// Plot-area mapping for one axis, linear or log10.
struct Axis {
  double lo = 0, hi = 1;
  bool log = false;
  float p0 = 0, p1 = 1;  // pixel positions of lo and hi
  float map(double v) const {
    const double a = log ? std::log10(lo) : lo, b = log ? std::log10(hi) : hi;
    const double x = log ? std::log10(v) : v;
    // Halves first: x - a overflows for values near +-DBL_MAX.
    return p0 + static_cast<float>((x / 2 - a / 2) / (b / 2 - a / 2)) * (p1 - p0);
  }
};

}  // namespace

long training_tick_count(double lo, double hi, double step) {
  if (!(step > 0) || !std::isfinite(step) || !std::isfinite(lo) || !std::isfinite(hi) || hi < lo) {
    return 1;
  }
  const double n = std::floor((hi / 2 - lo / 2) / (step / 2) * (1 + 1e-9) + 1e-6) + 1;
  return static_cast<long>(std::clamp(n, 1.0, 1000.0));
}

TrainingCurve parse_training_csv(std::string_view text, const std::string& source) {
  TrainingCurve curve;
  curve.source = source;
  std::size_t line_no = 0, pos = 0;
  bool header = false;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);  // CRLF files
    if (!header) {
      if (line != kHeader) {
        csv_fail(source, line_no,
                 "expected the header \"" + std::string(kHeader) + "\", got \"" +
                     std::string(line.substr(0, 80)) + "\"");
      }
      header = true;
      continue;
    }
    if (line.empty()) {
      if (pos >= text.size()) break;  // the final newline
      csv_fail(source, line_no, "empty line");
    }
    std::string_view f[3];
    std::size_t start = 0;
    for (int k = 0; k < 3; ++k) {
      const std::size_t comma = line.find(',', start);
      if (k < 2 && comma == std::string_view::npos) {
        csv_fail(source, line_no, "expected 3 comma-separated fields");
      }
      f[k] = line.substr(start, k < 2 ? comma - start : std::string_view::npos);
      start = comma + 1;
    }
    if (f[2].find(',') != std::string_view::npos) {
      csv_fail(source, line_no, "expected 3 comma-separated fields, got more");
    }
    TrainingRow row;
    const auto res = std::from_chars(f[0].data(), f[0].data() + f[0].size(), row.generation);
    if (f[0].empty() || res.ec != std::errc() || res.ptr != f[0].data() + f[0].size() ||
        row.generation < 0) {
      csv_fail(source, line_no,
               "generation \"" + std::string(f[0]) + "\" is not a non-negative integer");
    }
    if (!curve.rows.empty() && row.generation <= curve.rows.back().generation) {
      csv_fail(source, line_no,
               "generations must increase (" + std::to_string(row.generation) + " after " +
                   std::to_string(curve.rows.back().generation) + ")");
    }
    row.best_fitness = parse_double(f[1], source, line_no, "best_fitness");
    row.mean_fitness = parse_double(f[2], source, line_no, "mean_fitness");
    curve.rows.push_back(row);
  }
  if (!header)
    csv_fail(source, 1, "empty file, expected the header \"" + std::string(kHeader) + "\"");
  if (curve.rows.empty()) csv_fail(source, line_no, "no generations after the header");
  return curve;
}

TrainingCurve load_training_csv(const std::string& path) {
  return parse_training_csv(read_text_file(path, kMaxInputBytes), path);
}

namespace {

/// The plot's frame and the two axes fitted to the curve; `ystep` is the linear axis' tick step.
struct TrainingAxes {
  float px0, px1, py0, py1;
  Axis x, y;
  double ystep = 1;
};

TrainingAxes fit_training_axes(const TrainingCurve& curve, float S) {
  TrainingAxes a{0.12f * S, 0.96f * S, 0.09f * S, 0.88f * S, {}, {}, 1};
  double lo = curve.rows.front().best_fitness, hi = lo;
  for (const auto& r : curve.rows) {
    lo = std::min({lo, r.best_fitness, r.mean_fitness});
    hi = std::max({hi, r.best_fitness, r.mean_fitness});
  }
  a.x = Axis{static_cast<double>(curve.rows.front().generation),
             static_cast<double>(curve.rows.back().generation), false, a.px0, a.px1};
  if (a.x.hi <= a.x.lo) a.x.lo -= 0.5, a.x.hi += 0.5;
  Axis& y = a.y;
  y.p0 = a.py1;
  y.p1 = a.py0;
  y.log = lo > 0 && hi / lo > 100.0;
  if (y.log) {
    y.lo = std::pow(10.0, std::floor(std::log10(lo)));
    y.hi = std::pow(10.0, std::ceil(std::log10(hi)));
  } else {
    // Every quantity in halves: hi - lo overflows to inf for fitness near +-DBL_MAX (-9e307 and
    // 9e307), which made the step 1.0 and the tick loop below never advance.
    const double half_span = hi > lo ? hi / 2 - lo / 2 : std::max(0.5, std::abs(hi) / 2);
    a.ystep = nice_step(half_span * 1.1, 4);  // = nice_step(span * 1.1, 8), without overflow
    const double pad = hi > lo ? 0.0 : half_span;
    y.lo =
        std::max(-std::numeric_limits<double>::max(), std::floor((lo - pad) / a.ystep) * a.ystep);
    y.hi = std::min(std::numeric_limits<double>::max(), std::ceil((hi + pad) / a.ystep) * a.ystep);
    if (y.hi <= y.lo) y.hi = y.lo + a.ystep;
  }
  return a;
}

/// Grid lines and tick labels of both axes.
void draw_training_grid(DisplayList& dl, const TrainingAxes& a, float S, float u, float fs_tick,
                        const Font& font) {
  const Stroke grid{kGridGrey, std::max(1.0f, u)};
  // Vertical grid and generation ticks.
  const double xstep = std::max(1.0, nice_step(a.x.hi - a.x.lo, 10));
  const double g0 = std::ceil(a.x.lo / xstep) * xstep;
  const long gn = training_tick_count(g0, a.x.hi, xstep);
  for (long gi = 0; gi < gn; ++gi) {
    const double g = g0 + static_cast<double>(gi) * xstep;
    const float p = a.x.map(g);
    dl.line({p, a.py0}, {p, a.py1}, grid);
    dl.text(tick_label(g, xstep), {p, a.py1 + 0.006f * S + 1.15f * fs_tick}, fs_tick, kInk,
            Anchor::centre);
  }
  // Horizontal grid and fitness ticks.
  auto ytick = [&](double v, const std::string& label, bool major) {
    const float p = a.y.map(v);
    dl.line({a.px0, p}, {a.px1, p}, major ? grid : Stroke{Rgba{240, 240, 240, 255}, grid.width});
    if (major) {
      dl.text(label, {a.px0 - 0.008f * S, p + font.cap_height(fs_tick) / 2}, fs_tick, kInk,
              Anchor::right);
    }
  };
  if (a.y.log) {
    const int e0 = static_cast<int>(std::lround(std::log10(a.y.lo)));
    const int e1 = static_cast<int>(std::lround(std::log10(a.y.hi)));
    const int every = std::max(1, (e1 - e0 + 9) / 10);
    for (int e = e0; e <= e1; ++e) {
      const double v = std::pow(10.0, e);
      if ((e - e0) % every == 0) {
        ytick(v, std::abs(e) <= 4 ? tick_label(v, std::min(1.0, v)) : "1e" + std::to_string(e),
              true);
      }
      if (every == 1 && e < e1) {
        for (int m = 2; m <= 9; ++m) ytick(v * m, "", false);
      }
    }
  } else {
    // Counted, not accumulated: the loop ends whatever the magnitudes.
    const long n = training_tick_count(a.y.lo, a.y.hi, a.ystep);
    for (long i = 0; i < n; ++i) {
      const double v = a.y.lo + static_cast<double>(i) * a.ystep;
      ytick(v, tick_label(v, a.ystep), true);
    }
  }
}

/// The best and mean curves and their legend, top right inside the plot.
void draw_training_curves(DisplayList& dl, const TrainingCurve& curve, const TrainingAxes& a,
                          float S, float u, const Font& font) {
  // Points at non-positive values cannot be drawn on a log axis; there are none, since log scale
  // is only chosen when every value is positive.
  const Rgba best_c = robot_colour(0), mean_c = robot_colour(1);
  std::vector<Point> best, mean;
  for (const auto& r : curve.rows) {
    const float px = a.x.map(static_cast<double>(r.generation));
    best.push_back({px, a.y.map(r.best_fitness)});
    mean.push_back({px, a.y.map(r.mean_fitness)});
  }
  const Stroke best_s{best_c, 3.0f * u}, mean_s{mean_c, 3.0f * u, Dash::dashed};
  if (best.size() == 1) {
    dl.circle(best[0], 5 * u, best_c, std::nullopt);
    dl.circle(mean[0], 5 * u, mean_c, std::nullopt);
  } else {
    dl.polyline(mean, mean_s);
    dl.polyline(best, best_s);
  }
  const float fs = 0.013f * S, row = 0.026f * S;
  const float lw =
      0.05f * S +
      std::max(font.text_width("best fitness", fs), font.text_width("mean fitness", fs)) +
      0.03f * S;
  const float lx1 = a.px1 - 0.015f * S, lx0 = lx1 - lw, ly0 = a.py0 + 0.015f * S;
  dl.rect(lx0, ly0, lx1, ly0 + 2.6f * row, Rgba{255, 255, 255, 235}, Stroke{kGridGrey, 1.5f * u});
  const float base_off = row / 2 + font.cap_height(fs) / 2;
  for (int k = 0; k < 2; ++k) {
    const float ry = ly0 + 0.3f * row + k * row;
    dl.line({lx0 + 0.012f * S, ry + row / 2}, {lx0 + 0.05f * S, ry + row / 2},
            k == 0 ? best_s : mean_s);
    dl.text(k == 0 ? "best fitness" : "mean fitness", {lx0 + 0.062f * S, ry + base_off}, fs, kInk);
  }
}

}  // namespace

DisplayList build_training_plot(const TrainingCurve& curve, int size, const Font& font) {
  const float S = static_cast<float>(size);
  const float u = std::max(0.5f, S / 1600.0f);
  DisplayList dl;
  dl.width = dl.height = size;
  const TrainingAxes a = fit_training_axes(curve, S);
  const float fs_tick = 0.0125f * S, fs_axis = 0.0145f * S;
  draw_training_grid(dl, a, S, u, fs_tick, font);
  dl.rect(a.px0, a.py0, a.px1, a.py1, std::nullopt, Stroke{kGrey, 2.0f * u});
  dl.text("generation",
          {(a.px0 + a.px1) / 2, a.py1 + 0.006f * S + 1.15f * fs_tick + 1.7f * fs_axis}, fs_axis,
          kInk, Anchor::centre);
  dl.text(a.y.log ? "fitness (log scale)" : "fitness", {0.035f * S, (a.py0 + a.py1) / 2}, fs_axis,
          kInk, Anchor::centre, true);
  const std::string title = "Training convergence \u00b7 " +
                            std::filesystem::path(curve.source).filename().string() + " \u00b7 " +
                            std::to_string(curve.rows.size()) + " generations";
  dl.text(title, {S / 2, 0.055f * S}, fit(font, title, 0.019f * S, 0.94f * S), kInk,
          Anchor::centre);
  draw_training_curves(dl, curve, a, S, u, font);
  return dl;
}

void write_training_plot(const TrainingCurve& curve, const PlotOptions& options,
                         const std::string& png_path, const std::string& svg_path) {
  const int size = resolve_figure(options).width_px;
  if (png_path.empty() && svg_path.empty())
    throw RenderError("training plot: no output file given");
  if (!png_path.empty()) check_writable(png_path);
  if (!svg_path.empty()) check_writable(svg_path);
  const Font font(options.font_path);
  const DisplayList dl = build_training_plot(curve, size, font);
  if (!png_path.empty()) {
    Rasterizer raster;
    write_file_atomic(png_path, encode_png(raster.draw(dl, font)));
  }
  if (!svg_path.empty()) write_file_atomic(svg_path, to_svg(dl));
}

}  // namespace multinav::render
