// The PDF back end: the display list drawn with cairo onto a PDF surface. Lines, circles and
// polygons stay vector paths and text stays text (DejaVu Sans through FreeType, the same font file
// as the raster's, embedded as a subset), so a figure scales and its labels can be searched.
#include <cairo-ft.h>
#include <cairo-pdf.h>
#include <cairo.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "render/display_list.hpp"
#include "render/font.hpp"

namespace multinav::render {
namespace {

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void source(cairo_t* cr, Rgba c) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, c.a / 255.0);
}

void stroke_with(cairo_t* cr, const Stroke& s, float length) {
  source(cr, s.colour);
  cairo_set_line_width(cr, s.width);
  if (!draw_dashed(s, length)) {
    cairo_set_dash(cr, nullptr, 0, 0);
  } else {
    const bool dashed = s.dash == Dash::dashed;
    const double pattern[2] = {s.width * (dashed ? kDashOn : kDotOn),
                               s.width * (dashed ? kDashOff : kDotOff)};
    cairo_set_dash(cr, pattern, 2, 0);
  }
  cairo_stroke_preserve(cr);
}

/// Finite and on a sane scale (cairo's fixed-point coordinates saturate far outside any page).
double coord(float v) {
  if (!std::isfinite(v)) return std::isnan(v) ? 0.0 : (v > 0 ? 1e6 : -1e6);
  return std::clamp(static_cast<double>(v), -1e6, 1e6);
}

float length_of(const std::vector<Point>& pts) {
  float l = 0.0f;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    l += std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);
  }
  return l;
}

void path(cairo_t* cr, const std::vector<Point>& pts, bool closed) {
  cairo_new_path(cr);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i == 0) {
      cairo_move_to(cr, coord(pts[i].x), coord(pts[i].y));
    } else {
      cairo_line_to(cr, coord(pts[i].x), coord(pts[i].y));
    }
  }
  if (closed) cairo_close_path(cr);
}

struct FtFont {
  std::vector<unsigned char> bytes;  // FreeType reads the file from here for the face's life
  FT_Library lib = nullptr;
  FT_Face face = nullptr;
  ~FtFont() {
    if (face) FT_Done_Face(face);
    if (lib) FT_Done_FreeType(lib);
  }
};

/// Frees the FreeType face when cairo drops its last reference to the font face (cairo caches
/// faces beyond cairo_font_face_destroy).
const cairo_user_data_key_t kFtKey{};
void free_ft(void* p) {
  delete static_cast<FtFont*>(p);
}

}  // namespace

std::string to_pdf(const DisplayList& list, float px_per_pt, const Font& font) {
  if (!(px_per_pt > 0)) throw std::invalid_argument("to_pdf: px_per_pt must be positive");
  std::string out;
  const double w_pt = list.width / static_cast<double>(px_per_pt);
  const double h_pt = list.height / static_cast<double>(px_per_pt);
  cairo_surface_t* surface = cairo_pdf_surface_create_for_stream(append, &out, w_pt, h_pt);
  // A fixed date keeps the file the same for the same report.
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, "2000-01-01T00:00:00Z");
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "multinav");
  cairo_t* cr = cairo_create(surface);

  // The font: the same bytes the raster draws with.
  cairo_font_face_t* face = nullptr;
  auto ft = std::make_unique<FtFont>();
  ft->bytes = font.bytes();
  if (FT_Init_FreeType(&ft->lib) == 0 &&
      FT_New_Memory_Face(ft->lib, ft->bytes.data(), static_cast<FT_Long>(ft->bytes.size()), 0,
                         &ft->face) == 0) {
    face = cairo_ft_font_face_create_for_ft_face(ft->face, 0);
    if (cairo_font_face_set_user_data(face, &kFtKey, ft.get(), free_ft) == CAIRO_STATUS_SUCCESS) {
      ft.release();
    }
    cairo_set_font_face(cr, face);
  }
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_set_font_options(cr, fo);

  cairo_scale(cr, 1.0 / px_per_pt, 1.0 / px_per_pt);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  cairo_set_miter_limit(cr, 4.0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  source(cr, list.background);
  cairo_rectangle(cr, 0, 0, list.width, list.height);
  cairo_fill(cr);

  for (const Command& c : list.commands) {
    if (!on_canvas(c, list)) continue;
    if (const auto* pl = std::get_if<PolylineCmd>(&c)) {
      if (pl->points.size() < 2) continue;
      path(cr, pl->points, pl->closed);
      stroke_with(cr, pl->stroke, length_of(pl->points));
    } else if (const auto* ci = std::get_if<CircleCmd>(&c)) {
      cairo_new_path(cr);
      cairo_arc(cr, coord(ci->centre.x), coord(ci->centre.y), std::max(0.0, coord(ci->radius)), 0,
                2 * M_PI);
      cairo_close_path(cr);
      if (ci->fill) {
        source(cr, *ci->fill);
        cairo_fill_preserve(cr);
      }
      if (ci->stroke) stroke_with(cr, *ci->stroke, 2 * static_cast<float>(M_PI) * ci->radius);
    } else if (const auto* po = std::get_if<PolygonCmd>(&c)) {
      if (po->points.size() < 3) continue;
      path(cr, po->points, true);
      if (po->fill) {
        source(cr, *po->fill);
        cairo_fill_preserve(cr);
      }
      if (po->stroke) stroke_with(cr, *po->stroke, length_of(po->points));
    } else if (const auto* tx = std::get_if<TextCmd>(&c)) {
      const std::string text = valid_text(tx->text);
      if (text.empty()) continue;
      // Anchors from the same metrics the raster uses, so both place text alike.
      const float width = font.text_width(text, tx->size_px);
      const double dx = tx->anchor == Anchor::left     ? 0.0
                        : tx->anchor == Anchor::centre ? -width / 2.0
                                                       : -static_cast<double>(width);
      cairo_save(cr);
      cairo_translate(cr, coord(tx->pos.x), coord(tx->pos.y));
      if (tx->vertical) cairo_rotate(cr, -M_PI / 2);
      cairo_set_font_size(cr, tx->size_px);
      source(cr, tx->colour);
      cairo_move_to(cr, dx, 0);
      cairo_show_text(cr, text.c_str());
      cairo_restore(cr);
    }
    cairo_new_path(cr);
  }
  cairo_show_page(cr);
  const cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t surface_status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (face) cairo_font_face_destroy(face);
  cairo_font_options_destroy(fo);
  if (status != CAIRO_STATUS_SUCCESS || surface_status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(
        std::string("PDF output failed: ") +
        cairo_status_to_string(status != CAIRO_STATUS_SUCCESS ? status : surface_status));
  }
  return out;
}

}  // namespace multinav::render
