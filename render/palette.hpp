// The robots' colours and line styles and the contact colour: the one definition that the path
// plot and the frames (render/plot_common.cpp), the HTML viewer (viewer.cpp injects it into the
// page) and the Python module (tools/python) use. Standard headers only, so the viewer and the
// bindings take it without the drawing library.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace multinav::render {

struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

/// 0xRRGGBB as an opaque colour.
constexpr Rgba rgb_hex(std::uint32_t rgb) {
  return {static_cast<std::uint8_t>((rgb >> 16) & 0xff),
          static_cast<std::uint8_t>((rgb >> 8) & 0xff), static_cast<std::uint8_t>(rgb & 0xff), 255};
}

/// 0xRRGGBB as CSS text, "#rrggbb".
inline std::string css_hex(std::uint32_t rgb) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string text = "#";
  for (int shift = 20; shift >= 0; shift -= 4) text += kDigits[(rgb >> shift) & 0xf];
  return text;
}

/// The robots' colours, in order: Okabe & Ito (2008), "Color Universal Design" (without yellow,
/// which vanishes on white), then five of Paul Tol's "muted" colours that stay apart from them.
/// None is pure red: red is for contacts only.
inline constexpr std::array<std::uint32_t, 12> kRobotPaletteHex = {
    0x0072b2, 0xe69f00, 0x009e73, 0xcc79a7, 0x56b4e9, 0xd55e00,
    0x000000, 0x332288, 0x999933, 0x882255, 0x44aa99, 0x787878};
inline constexpr std::size_t kPaletteSize = kRobotPaletteHex.size();
/// After kPaletteSize robots the colours repeat dashed, then dotted (render's Dash values), so
/// 3 * kPaletteSize robots have distinct styles.
inline constexpr std::size_t kLineStyleCount = 3;

/// Contacts: the only pure red in any drawing.
inline constexpr std::uint32_t kContactRedHex = 0xdc0000;
inline constexpr Rgba kContactRed = rgb_hex(kContactRedHex);

/// Stuck robots and the robots they are behind (the viewer): a purple no robot has.
inline constexpr std::uint32_t kStuckPurpleHex = 0xb000e0;

}  // namespace multinav::render
