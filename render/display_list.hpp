// A drawing as a list of resolution-independent primitives (polylines, circles, convex polygons,
// text) in pixel coordinates, y pointing down. Plots are built once as a DisplayList and then sent
// either to the OpenGL rasterizer (PNG) or to the SVG writer, so both outputs show the same thing.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "render/palette.hpp"

namespace multinav::render {

/// Pixel coordinates: x to the right, y down, origin at the image's top-left corner.
struct Point {
  float x = 0.0f, y = 0.0f;
};

enum class Dash { solid, dashed, dotted };

struct Stroke {
  Rgba colour;
  float width = 1.0f;
  Dash dash = Dash::solid;
};

// gcc 12 reports the implicit moves of these aggregates inside std::variant (vector growth) as
// "may be used uninitialized"; a known false positive (GCC bug 105593 family).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

struct PolylineCmd {
  std::vector<Point> points;
  Stroke stroke;
  bool closed = false;
};

struct CircleCmd {
  Point centre;
  float radius = 1.0f;
  std::optional<Rgba> fill;
  std::optional<Stroke> stroke;
};

/// A convex polygon (filled as a fan), optionally outlined.
struct PolygonCmd {
  std::vector<Point> points;
  std::optional<Rgba> fill;
  std::optional<Stroke> stroke;
};

enum class Anchor { left, centre, right };

/// One line of text. `pos` is on the baseline, at the left end, centre or right end depending on
/// `anchor`. Vertical text reads bottom to top (rotated 90 degrees counter-clockwise), `pos` then
/// being the anchor point on the rotated baseline.
struct TextCmd {
  std::string text;  // UTF-8
  Point pos;
  float size_px = 12.0f;
  Rgba colour;
  Anchor anchor = Anchor::left;
  bool vertical = false;
};

/// Opens (`id` not empty) or closes (`id` empty) a named group of the commands between: SVG
/// writes <g id="...">; the raster and PDF back ends draw the commands and ignore the grouping.
struct GroupCmd {
  std::string id;
};

using Command = std::variant<PolylineCmd, CircleCmd, PolygonCmd, TextCmd, GroupCmd>;

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

/// Dash pattern (on, off) as multiples of the stroke width; shared by both backends.
inline constexpr float kDashOn = 5.0f, kDashOff = 3.0f;
inline constexpr float kDotOn = 1.0f, kDotOff = 1.6f;

/// Most dash periods one stroke is cut into: a longer dashed stroke (a path or ring far larger
/// than the image, in a pathological report) is drawn solid, which keeps the work bounded.
inline constexpr float kMaxDashPeriods = 20000.0f;
/// Whether stroke `s` is drawn dashed along `length` px (false: solid, or too many periods).
inline bool draw_dashed(const Stroke& s, float length) {
  if (s.dash == Dash::solid || !(s.width > 0.0f)) return false;
  const float period = s.width * (s.dash == Dash::dashed ? kDashOn + kDashOff : kDotOn + kDotOff);
  return std::isfinite(length) && length / period <= kMaxDashPeriods;
}

struct DisplayList;
/// False when the command lies entirely outside the list's canvas (bounding box and stroke
/// width); back ends skip such commands.
bool on_canvas(const Command& c, const DisplayList& list);

struct DisplayList {
  int width = 0, height = 0;
  Rgba background{255, 255, 255, 255};
  std::vector<Command> commands;

  void line(Point a, Point b, const Stroke& s) { polyline({a, b}, s); }
  void polyline(std::vector<Point> pts, const Stroke& s, bool closed = false) {
    // Built in place: gcc 12 misreports moved-in aggregates inside std::variant as uninitialized.
    auto& cmd = std::get<PolylineCmd>(commands.emplace_back(std::in_place_type<PolylineCmd>));
    cmd.points = std::move(pts);
    cmd.stroke = s;
    cmd.closed = closed;
  }
  void circle(Point c, float r, std::optional<Rgba> fill, std::optional<Stroke> stroke) {
    commands.push_back(CircleCmd{c, r, fill, stroke});
  }
  void polygon(std::vector<Point> pts, std::optional<Rgba> fill, std::optional<Stroke> stroke) {
    commands.push_back(PolygonCmd{std::move(pts), fill, stroke});
  }
  void rect(float x0, float y0, float x1, float y1, std::optional<Rgba> fill,
            std::optional<Stroke> stroke) {
    polygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, fill, stroke);
  }
  /// Groups nest; every begin_group needs its end_group. `id` must be a valid XML name.
  void begin_group(std::string id) { commands.push_back(GroupCmd{std::move(id)}); }
  void end_group() { commands.push_back(GroupCmd{}); }
  void text(std::string s, Point pos, float size, Rgba colour, Anchor anchor = Anchor::left,
            bool vertical = false) {
    commands.push_back(TextCmd{std::move(s), pos, size, colour, anchor, vertical});
  }
};

/// The display list as a standalone SVG document (text in DejaVu Sans, same coordinates). With
/// `px_per_pt` > 0 the width and height are given in points (the figure's physical size).
std::string to_svg(const DisplayList& list, float px_per_pt = 0.0f);

class Font;
/// The display list as a one-page vector PDF (cairo): lines stay lines, text stays text (the
/// font's file, embedded as a subset), the page `list.width / px_per_pt` by
/// `list.height / px_per_pt` points.
std::string to_pdf(const DisplayList& list, float px_per_pt, const Font& font);

/// `text` as valid UTF-8 without characters XML 1.0 and PDF strings cannot carry: invalid bytes,
/// control characters (U+0000 ...), surrogates, U+FFFE/U+FFFF all become U+FFFD.
std::string valid_text(std::string_view text);

}  // namespace multinav::render
