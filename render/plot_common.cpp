#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

#include "render/drawings.hpp"

namespace multinav::render {

Rgba robot_colour(std::size_t index) {
  return rgb_hex(kRobotPaletteHex[index % kPaletteSize]);
}

Dash robot_dash(std::size_t index) {
  switch ((index / kPaletteSize) % kLineStyleCount) {
    case 0:
      return Dash::solid;
    case 1:
      return Dash::dashed;
    default:
      return Dash::dotted;
  }
}

Rgba scale_colour(double f) {
  // Viridis (perceptually uniform, colour-blind safe, prints in grey), 9 stops, 0xRRGGBB.
  static constexpr std::array<std::uint32_t, 9> kStops = {
      0x440154, 0x472d7b, 0x3b528b, 0x2c728e, 0x21918c, 0x28ae80, 0x5ec962, 0xaddc30, 0xfde725};
  if (!(f > 0)) f = 0;  // nan too
  f = std::min(f, 1.0);
  const double x = f * (kStops.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(x), kStops.size() - 2);
  const double w = x - static_cast<double>(i);
  auto mix = [w](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + (b - a) * w));
  };
  const Rgba a = rgb_hex(kStops[i]), b = rgb_hex(kStops[i + 1]);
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
