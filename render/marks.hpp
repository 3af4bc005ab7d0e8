// Markers shared by the drawings and their legends (start, goal, contact), sized from one radius
// so the legend shows exactly what the plot shows.
#pragma once

#include <algorithm>
#include <string>

#include "render/display_list.hpp"
#include "render/drawings.hpp"
#include "render/font.hpp"

namespace multinav::render {

/// The largest size <= `size` at which `text` is at most `max_width` wide.
inline float fit(const Font& font, const std::string& text, float size, float max_width) {
  const float w = font.text_width(text, size);
  return w > max_width && w > 0 ? size * max_width / w : size;
}

class Marks {
 public:
  /// Markers of radius `radius` [px] (the start disk; the others in proportion) drawn with lines
  /// of `unit` [px] per width unit.
  Marks(const Font& font, float radius, float unit) : font_(font), r_(radius), u_(unit) {}
  /// Sized from an image side (the frames): radius 1.05 % of the side, unit 1 px at 1600 px.
  static Marks for_side(const Font& font, float side) {
    return Marks(font, 0.0105f * side, std::max(0.5f, side / 1600.0f));
  }
  float radius() const { return r_; }

  /// Filled disk in the robot's colour with its number in white.
  void start(DisplayList& dl, Point c, Rgba colour, const std::string& label) const {
    const float r = r_;
    dl.circle(c, r, colour, Stroke{Rgba{255, 255, 255, 255}, 1.5f * u_});
    number(dl, c, r, Rgba{255, 255, 255, 255}, label);
  }

  /// Open square (white inside) outlined in the robot's colour, number in that colour.
  void goal(DisplayList& dl, Point c, Rgba colour, const std::string& label) const {
    const float h = 0.952f * r_;
    dl.rect(c.x - h, c.y - h, c.x + h, c.y + h, Rgba{255, 255, 255, 255},
            Stroke{colour, 2.6f * u_});
    number(dl, c, h, colour, label);
  }

  /// Black open diamond: where two robots came closest.
  void closest(DisplayList& dl, Point c) const {
    const float a = 1.048f * r_;
    const Rgba ink{0, 0, 0, 255};
    dl.polyline({{c.x, c.y - a}, {c.x + a, c.y}, {c.x, c.y + a}, {c.x - a, c.y}, {c.x, c.y - a}},
                Stroke{Rgba{255, 255, 255, 220}, 5.5f * u_});
    dl.polyline({{c.x, c.y - a}, {c.x + a, c.y}, {c.x, c.y + a}, {c.x - a, c.y}, {c.x, c.y - a}},
                Stroke{ink, 2.4f * u_});
  }

  /// Dashed black ring around a robot's footprint: it yielded (partial coordination) here, as the
  /// frames draw a yielding robot.
  void yielded(DisplayList& dl, Point c, float robot_px) const {
    dl.circle(c, std::max(robot_px, 0.381f * r_) + 2.0f * u_, std::nullopt,
              Stroke{Rgba{0, 0, 0, 200}, 2.0f * u_, Dash::dashed});
  }

  /// Red cross in a red ring, with a white halo so it shows on top of any path.
  /// `intensity` in (0, 1] fades it (frames flash contacts around their time).
  void contact(DisplayList& dl, Point c, float intensity) const {
    const float a = 0.81f * r_;
    const auto alpha = static_cast<std::uint8_t>(std::clamp(intensity, 0.0f, 1.0f) * 255.0f);
    Rgba red = kContactRed;
    red.a = alpha;
    const Rgba halo{255, 255, 255, static_cast<std::uint8_t>(alpha * 0.85f)};
    dl.line({c.x - a, c.y - a}, {c.x + a, c.y + a}, Stroke{halo, 6.0f * u_});
    dl.line({c.x - a, c.y + a}, {c.x + a, c.y - a}, Stroke{halo, 6.0f * u_});
    dl.line({c.x - a, c.y - a}, {c.x + a, c.y + a}, Stroke{red, 3.2f * u_});
    dl.line({c.x - a, c.y + a}, {c.x + a, c.y - a}, Stroke{red, 3.2f * u_});
    dl.circle(c, 1.55f * a, std::nullopt, Stroke{red, 2.4f * u_});
  }

 private:
  void number(DisplayList& dl, Point c, float half, Rgba colour, const std::string& label) const {
    if (label.empty()) return;
    const float fs = fit(font_, label, r_, 1.7f * half);
    dl.text(label, {c.x, c.y + font_.cap_height(fs) / 2}, fs, colour, Anchor::centre);
  }

  const Font& font_;
  float r_, u_;
};

}  // namespace multinav::render
