#include "render/display_list.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "render/font.hpp"

namespace multinav::render {
namespace {

/// Locale-independent number with at most 2 decimals (the C++ locale never leaks into SVG).
void num(std::string& out, float v) {
  // Always a valid SVG number: non-finite values (nan, inf) and coordinates far off the canvas
  // are clamped; anything beyond +-1e7 px is outside every image anyway.
  constexpr float kFar = 1e7f;
  if (std::isnan(v)) v = 0.0f;
  v = std::clamp(v, -kFar, kFar);
  char buf[48];
  const auto res =
      std::to_chars(buf, buf + sizeof buf, static_cast<double>(v), std::chars_format::fixed, 2);
  std::string_view s(buf, static_cast<std::size_t>(res.ptr - buf));
  // Trim "12.50" -> "12.5", "3.00" -> "3".
  if (s.find('.') != std::string_view::npos) {
    while (s.back() == '0') s.remove_suffix(1);
    if (s.back() == '.') s.remove_suffix(1);
  }
  if (s == "-0") s = "0";
  out += s;
}

void attr(std::string& out, const char* name, float v) {
  out += ' ';
  out += name;
  out += "=\"";
  num(out, v);
  out += '"';
}

std::string hex(Rgba c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

void paint(std::string& out, const char* what, Rgba c) {
  out += ' ';
  out += what;
  out += "=\"" + hex(c) + '"';
  if (c.a != 255) {
    out += ' ';
    out += what;
    out += "-opacity=\"";
    num(out, static_cast<float>(c.a) / 255.0f);
    out += '"';
  }
}

void stroke(std::string& out, const Stroke& s) {
  paint(out, "stroke", s.colour);
  attr(out, "stroke-width", s.width);
  if (s.dash != Dash::solid) {
    const bool dashed = s.dash == Dash::dashed;
    out += " stroke-dasharray=\"";
    num(out, s.width * (dashed ? kDashOn : kDotOn));
    out += ' ';
    num(out, s.width * (dashed ? kDashOff : kDotOff));
    out += '"';
  }
}

void points(std::string& out, const std::vector<Point>& pts) {
  out += " points=\"";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i) out += ' ';
    num(out, pts[i].x);
    out += ',';
    num(out, pts[i].y);
  }
  out += '"';
}

/// Text as XML character data: markup characters escaped, anything XML does not allow replaced.
void escaped(std::string& out, const std::string& text) {
  for (char c : valid_text(text)) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
}

}  // namespace

bool on_canvas(const Command& c, const DisplayList& list) {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0, pad = 0;
  auto box = [&](const std::vector<Point>& pts) {
    if (pts.empty()) return false;
    x0 = x1 = pts[0].x;
    y0 = y1 = pts[0].y;
    for (const Point& p : pts) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
    return true;
  };
  if (const auto* pl = std::get_if<PolylineCmd>(&c)) {
    if (!box(pl->points)) return false;
    pad = pl->stroke.width;
  } else if (const auto* po = std::get_if<PolygonCmd>(&c)) {
    if (!box(po->points)) return false;
    pad = po->stroke ? po->stroke->width : 0.0f;
  } else if (const auto* ci = std::get_if<CircleCmd>(&c)) {
    const float r = ci->radius + (ci->stroke ? ci->stroke->width : 0.0f);
    x0 = ci->centre.x - r, x1 = ci->centre.x + r, y0 = ci->centre.y - r, y1 = ci->centre.y + r;
    // A ring that encloses the whole canvas draws nothing on it.
    if (!ci->fill && ci->stroke) {
      const float inner = ci->radius - ci->stroke->width;
      const float dx = std::max(std::abs(ci->centre.x), std::abs(ci->centre.x - list.width));
      const float dy = std::max(std::abs(ci->centre.y), std::abs(ci->centre.y - list.height));
      if (inner > 0 && std::hypot(dx, dy) < inner - 2.0f) return false;
    }
  } else if (const auto* tx = std::get_if<TextCmd>(&c)) {
    // Generous: text reaches at most about its size per character from its anchor.
    const float reach = tx->size_px * (static_cast<float>(tx->text.size()) + 1.0f);
    x0 = tx->pos.x - reach, x1 = tx->pos.x + reach, y0 = tx->pos.y - reach, y1 = tx->pos.y + reach;
  } else {
    return true;  // groups
  }
  pad += 2.0f;  // antialiasing feather
  const bool finite =
      std::isfinite(x0) && std::isfinite(x1) && std::isfinite(y0) && std::isfinite(y1);
  return finite && x1 + pad >= 0 && y1 + pad >= 0 && x0 - pad <= static_cast<float>(list.width) &&
         y0 - pad <= static_cast<float>(list.height);
}

std::string valid_text(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char32_t cp : decode_utf8(text)) {
    const bool allowed = cp == 0x9 || cp == 0xA || cp == 0xD || (cp >= 0x20 && cp <= 0xD7FF) ||
                         (cp >= 0xE000 && cp <= 0xFFFD) || (cp >= 0x10000 && cp <= 0x10FFFF);
    if (!allowed) cp = 0xFFFD;
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }
  return out;
}

std::string to_svg(const DisplayList& list, float px_per_pt) {
  std::string out;
  out.reserve(1 << 16);
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\"";
  if (px_per_pt > 0) {
    // Physical size, so that an editor or a browser shows it at the figure's size.
    out += " width=\"";
    num(out, static_cast<float>(list.width) / px_per_pt);
    out += "pt\" height=\"";
    num(out, static_cast<float>(list.height) / px_per_pt);
    out += "pt\"";
  } else {
    attr(out, "width", static_cast<float>(list.width));
    attr(out, "height", static_cast<float>(list.height));
  }
  out += " viewBox=\"0 0 " + std::to_string(list.width) + ' ' + std::to_string(list.height) + "\"";
  out += " font-family=\"DejaVu Sans, Verdana, sans-serif\">\n";
  out += "<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\"";
  paint(out, "fill", list.background);
  out += "/>\n";
  int open_groups = 0;  // unbalanced lists still give a valid document
  for (const Command& c : list.commands) {
    if (const auto* pl = std::get_if<PolylineCmd>(&c)) {
      out += pl->closed ? "<polygon" : "<polyline";
      points(out, pl->points);
      out += " fill=\"none\" stroke-linejoin=\"miter\" stroke-miterlimit=\"4\"";
      stroke(out, pl->stroke);
      out += "/>\n";
    } else if (const auto* ci = std::get_if<CircleCmd>(&c)) {
      out += "<circle";
      attr(out, "cx", ci->centre.x);
      attr(out, "cy", ci->centre.y);
      attr(out, "r", ci->radius);
      if (ci->fill) {
        paint(out, "fill", *ci->fill);
      } else {
        out += " fill=\"none\"";
      }
      if (ci->stroke) stroke(out, *ci->stroke);
      out += "/>\n";
    } else if (const auto* po = std::get_if<PolygonCmd>(&c)) {
      out += "<polygon";
      points(out, po->points);
      if (po->fill) {
        paint(out, "fill", *po->fill);
      } else {
        out += " fill=\"none\"";
      }
      if (po->stroke) {
        out += " stroke-linejoin=\"miter\"";
        stroke(out, *po->stroke);
      }
      out += "/>\n";
    } else if (const auto* g = std::get_if<GroupCmd>(&c)) {
      if (g->id.empty()) {
        if (open_groups > 0) {
          out += "</g>\n";
          --open_groups;
        }
      } else {
        out += "<g id=\"";
        escaped(out, g->id);
        out += "\">\n";
        ++open_groups;
      }
    } else if (const auto* tx = std::get_if<TextCmd>(&c)) {
      out += "<text";
      attr(out, "x", tx->pos.x);
      attr(out, "y", tx->pos.y);
      attr(out, "font-size", tx->size_px);
      paint(out, "fill", tx->colour);
      if (tx->anchor == Anchor::centre) out += " text-anchor=\"middle\"";
      if (tx->anchor == Anchor::right) out += " text-anchor=\"end\"";
      if (tx->vertical) {
        out += " transform=\"rotate(-90 ";
        num(out, tx->pos.x);
        out += ' ';
        num(out, tx->pos.y);
        out += ")\"";
      }
      out += '>';
      escaped(out, tx->text);
      out += "</text>\n";
    }
  }
  for (; open_groups > 0; --open_groups) out += "</g>\n";
  out += "</svg>\n";
  return out;
}

}  // namespace multinav::render
