#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

#include "render/drawings.hpp"

namespace multinav::render {

namespace {
// Okabe & Ito (2008), "Color Universal Design" (without yellow, which vanishes on white), then
// five of Paul Tol's "muted" colours that stay apart from them: 12 colours, none pure red (red is
// for contacts only).
constexpr std::array<Rgba, kPaletteSize> kPalette = {{{0, 114, 178, 255},
                                                      {230, 159, 0, 255},
                                                      {0, 158, 115, 255},
                                                      {204, 121, 167, 255},
                                                      {86, 180, 233, 255},
                                                      {213, 94, 0, 255},
                                                      {0, 0, 0, 255},
                                                      {51, 34, 136, 255},
                                                      {153, 153, 51, 255},
                                                      {136, 34, 85, 255},
                                                      {68, 170, 153, 255},
                                                      {120, 120, 120, 255}}};
}  // namespace

Rgba robot_colour(std::size_t index) {
  return kPalette[index % kPalette.size()];
}

Dash robot_dash(std::size_t index) {
  switch ((index / kPaletteSize) % 3) {
    case 0:
      return Dash::solid;
    case 1:
      return Dash::dashed;
    default:
      return Dash::dotted;
  }
}

Rgba scale_colour(double f) {
  // Viridis (perceptually uniform, colour-blind safe, prints in grey), 9 stops.
  static constexpr std::array<Rgba, 9> kStops = {{{68, 1, 84, 255},
                                                  {71, 45, 123, 255},
                                                  {59, 82, 139, 255},
                                                  {44, 114, 142, 255},
                                                  {33, 145, 140, 255},
                                                  {40, 174, 128, 255},
                                                  {94, 201, 98, 255},
                                                  {173, 220, 48, 255},
                                                  {253, 231, 37, 255}}};
  if (!(f > 0)) f = 0;  // nan too
  f = std::min(f, 1.0);
  const double x = f * (kStops.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(x), kStops.size() - 2);
  const double w = x - static_cast<double>(i);
  auto mix = [w](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + (b - a) * w));
  };
  const Rgba a = kStops[i], b = kStops[i + 1];
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b), 255};
}

double nice_step(double range, int max_ticks) {
  if (!(range > 0) || !std::isfinite(range)) return 1.0;
  const double raw = range / std::max(1, max_ticks);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw * (1 - 1e-9)) return m * mag;
  }
  return 10.0 * mag;
}

std::string fixed_text(double value, int digits) {
  char buf[64];
  const auto res =
      std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed, std::max(0, digits));
  std::string s(buf, res.ptr);
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);  // "-0.0"
  return s;
}

std::string tick_label(double value, double step) {
  if (step >= 1e5 || (std::abs(value) >= 1e6)) {
    // Scientific for huge values: 2e+06 style is unreadable, use "2e6".
    const int e =
        static_cast<int>(std::floor(std::log10(std::abs(value) > 0 ? std::abs(value) : 1)));
    const double m = value / std::pow(10.0, e);
    return fixed_text(m, std::abs(m - std::round(m)) < 1e-9 ? 0 : 1) + "e" + std::to_string(e);
  }
  const int digits = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  return fixed_text(value, digits);
}

}  // namespace multinav::render
