// Figure options: the presets (physical width, resolution, text sizes in points), resolving and
// validating sizes once, and parsing the option words and robot lists of the command line.
#include <array>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>

#include "render/drawings.hpp"

namespace multinav::render {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << v;
  return s.str();
}

}  // namespace

FigureSize figure_preset(FigurePreset preset) {
  FigureSize f;
  switch (preset) {
    case FigurePreset::page:  // a full text width; 1600 px, the plot's size before presets
      f.width_in = 6.4, f.dpi = 250;
      f.tick_pt = 8, f.label_pt = 9, f.title_pt = 10, f.legend_pt = 8, f.line_pt = 0.29;
      break;
    case FigurePreset::column:  // one column of a two-column paper (journals ask 7-9 pt text)
      f.width_in = 3.5, f.dpi = 300;
      f.tick_pt = 7, f.label_pt = 8, f.title_pt = 8, f.legend_pt = 7, f.line_pt = 0.3;
      break;
    case FigurePreset::slide:  // most of a 16:9 slide, read from the back of the room
      f.width_in = 10, f.dpi = 160;
      f.tick_pt = 14, f.label_pt = 16, f.title_pt = 18, f.legend_pt = 14, f.line_pt = 0.6;
      break;
  }
  f.width_px = static_cast<int>(std::lround(f.width_in * f.dpi));
  return f;
}

FigureSize resolve_figure(const PlotOptions& o) {
  FigureSize f = figure_preset(o.figure);
  if (o.width_in != 0.0 &&
      (!std::isfinite(o.width_in) || o.width_in < kMinWidthIn || o.width_in > kMaxWidthIn)) {
    throw RenderError("--width-in " + num(o.width_in) + " is out of range [" + num(kMinWidthIn) +
                      ", " + num(kMaxWidthIn) + "] inches");
  }
  if (o.dpi != 0.0 && (!std::isfinite(o.dpi) || o.dpi < kMinDpi || o.dpi > kMaxDpi)) {
    throw RenderError("--dpi " + num(o.dpi) + " is out of range [" + num(kMinDpi) + ", " +
                      num(kMaxDpi) + "] px per inch");
  }
  if (o.size != 0 && (o.size < kMinSize || o.size > kMaxSize)) {
    throw RenderError("--width-px (or --size) " + std::to_string(o.size) + " is out of range [" +
                      std::to_string(kMinSize) + ", " + std::to_string(kMaxSize) + "] px");
  }
  // Two of (pixels, inches, dpi) fix the third; what is not given comes from the preset, the
  // physical width first (the text is sized for it).
  if (o.size != 0) {
    f.width_px = o.size;
    if (o.width_in != 0.0) {
      f.width_in = o.width_in;
      f.dpi = o.size / o.width_in;
    } else if (o.dpi != 0.0) {
      f.dpi = o.dpi;
      f.width_in = o.size / o.dpi;
    } else {
      f.dpi = o.size / f.width_in;
    }
  } else {
    if (o.width_in != 0.0) f.width_in = o.width_in;
    if (o.dpi != 0.0) f.dpi = o.dpi;
    const double px = std::round(f.width_in * f.dpi);
    if (px < kMinSize || px > kMaxSize) {
      throw RenderError("--width-in " + num(f.width_in) + " at --dpi " + num(f.dpi) + " is " +
                        num(px) + " px wide, out of range [" + std::to_string(kMinSize) + ", " +
                        std::to_string(kMaxSize) + "] px (lower --dpi)");
    }
    f.width_px = static_cast<int>(px);
  }
  return f;
}

/// The value named `text` among `choices` (name, value), or a RenderError that lists the names.
template <class E, std::size_t N>
E parse_choice(const char* option, const std::string& text,
               const std::array<std::pair<std::string_view, E>, N>& choices) {
  std::string names;
  for (const auto& [name, value] : choices) {
    if (name == text) return value;
    names += (names.empty() ? "" : ", ") + std::string(name);
  }
  throw RenderError(std::string(option) + " \"" + text + "\" is not one of " + names);
}

FigurePreset parse_figure_preset(const std::string& t) {
  return parse_choice<FigurePreset, 3>("--figure", t,
                                       {{{"column", FigurePreset::column},
                                         {"page", FigurePreset::page},
                                         {"slide", FigurePreset::slide}}});
}

Rings parse_rings(const std::string& t) {
  return parse_choice<Rings, 4>("--rings", t,
                                {{{"none", Rings::none},
                                  {"every-dt", Rings::every_dt},
                                  {"key-moments", Rings::key_moments},
                                  {"auto", Rings::automatic}}});
}

ColourBy parse_colour_by(const std::string& t) {
  return parse_choice<ColourBy, 3>(
      "--colour-by", t,
      {{{"robot", ColourBy::robot}, {"speed", ColourBy::speed}, {"time", ColourBy::time}}});
}

std::vector<int> parse_robot_list(const std::string& text) {
  auto bad = [&](const std::string& why) {
    throw RenderError("--robots \"" + text + "\": " + why +
                      " (expected ids and ranges, e.g. 1,4,7 or 1-20)");
  };
  auto integer = [&](std::string_view s) {
    int v = 0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
      bad("\"" + std::string(s) + "\" is not an integer");
    }
    return v;
  };
  std::set<int> ids;
  std::string_view rest(text);
  if (rest.empty()) bad("empty list");
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    // A '-' after the first character separates a range (ids may be negative: -3--1).
    const std::size_t dash = item.find('-', 1);
    if (dash == std::string_view::npos) {
      ids.insert(integer(item));
    } else {
      const int a = integer(item.substr(0, dash)), b = integer(item.substr(dash + 1));
      if (b < a) bad("range " + std::string(item) + " runs backwards");
      if (static_cast<long>(b) - a >= static_cast<long>(kMaxRobotList)) bad("range too long");
      for (long v = a; v <= b; ++v) ids.insert(static_cast<int>(v));
    }
    if (ids.size() > kMaxRobotList) bad("more than " + std::to_string(kMaxRobotList) + " ids");
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return {ids.begin(), ids.end()};
}

void check_robot_subset(const ReportView& report, const PlotOptions& options) {
  std::size_t found = 0;
  for (int id : options.robots) found += report.index_of(id) >= 0;
  if (!options.robots.empty() && found == 0) {
    throw RenderError("--robots: none of the ids is a robot of " + report.source);
  }
}

}  // namespace multinav::render
