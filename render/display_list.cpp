#include "render/display_list.hpp"

#include <charconv>
#include <cstdio>

namespace multinav::render {
namespace {

/// Locale-independent number with at most 2 decimals (the C++ locale never leaks into SVG).
void num(std::string& out, float v) {
  char buf[32];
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

void escaped(std::string& out, const std::string& text) {
  for (char c : text) {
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

std::string to_svg(const DisplayList& list) {
  std::string out;
  out.reserve(1 << 16);
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\"";
  attr(out, "width", static_cast<float>(list.width));
  attr(out, "height", static_cast<float>(list.height));
  out += " viewBox=\"0 0 " + std::to_string(list.width) + ' ' + std::to_string(list.height) + "\"";
  out += " font-family=\"DejaVu Sans, Verdana, sans-serif\">\n";
  out += "<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\"";
  paint(out, "fill", list.background);
  out += "/>\n";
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
  out += "</svg>\n";
  return out;
}

}  // namespace multinav::render
