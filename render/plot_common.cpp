#include <array>
#include <charconv>
#include <cmath>

#include "render/drawings.hpp"

namespace multinav::render {

Rgba robot_colour(std::size_t index) {
  // Okabe & Ito (2008), "Color Universal Design": safe for the common colour-vision deficiencies.
  static constexpr std::array<Rgba, 7> kPalette = {{{0, 114, 178, 255},
                                                    {230, 159, 0, 255},
                                                    {0, 158, 115, 255},
                                                    {204, 121, 167, 255},
                                                    {86, 180, 233, 255},
                                                    {213, 94, 0, 255},
                                                    {0, 0, 0, 255}}};
  return kPalette[index % kPalette.size()];
}

Dash robot_dash(std::size_t index) {
  switch ((index / 7) % 3) {
    case 0:
      return Dash::solid;
    case 1:
      return Dash::dashed;
    default:
      return Dash::dotted;
  }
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
