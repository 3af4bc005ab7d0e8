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
#include <string_view>
#include <vector>

#include "render/display_list.hpp"
#include "render/dynlib.hpp"
#include "render/font.hpp"

namespace multinav::render {
namespace {

// The entry points used here, resolved from the library on first use (render/dynlib.hpp).
#define MULTINAV_PDFAPI_FUNCTIONS(X)       \
  X(FT_Done_Face)                          \
  X(FT_Done_FreeType)                      \
  X(FT_Init_FreeType)                      \
  X(FT_New_Memory_Face)                    \
  X(cairo_arc)                             \
  X(cairo_close_path)                      \
  X(cairo_create)                          \
  X(cairo_destroy)                         \
  X(cairo_fill)                            \
  X(cairo_fill_preserve)                   \
  X(cairo_font_face_destroy)               \
  X(cairo_font_face_set_user_data)         \
  X(cairo_font_options_create)             \
  X(cairo_font_options_destroy)            \
  X(cairo_font_options_set_hint_metrics)   \
  X(cairo_font_options_set_hint_style)     \
  X(cairo_ft_font_face_create_for_ft_face) \
  X(cairo_line_to)                         \
  X(cairo_move_to)                         \
  X(cairo_new_path)                        \
  X(cairo_pdf_surface_create_for_stream)   \
  X(cairo_pdf_surface_set_metadata)        \
  X(cairo_rectangle)                       \
  X(cairo_restore)                         \
  X(cairo_rotate)                          \
  X(cairo_save)                            \
  X(cairo_scale)                           \
  X(cairo_set_dash)                        \
  X(cairo_set_font_face)                   \
  X(cairo_set_font_options)                \
  X(cairo_set_font_size)                   \
  X(cairo_set_line_cap)                    \
  X(cairo_set_line_join)                   \
  X(cairo_set_line_width)                  \
  X(cairo_set_miter_limit)                 \
  X(cairo_set_source_rgba)                 \
  X(cairo_show_page)                       \
  X(cairo_show_text)                       \
  X(cairo_status)                          \
  X(cairo_status_to_string)                \
  X(cairo_stroke_preserve)                 \
  X(cairo_surface_destroy)                 \
  X(cairo_surface_finish)                  \
  X(cairo_surface_status)                  \
  X(cairo_translate)

MULTINAV_LIBRARY_API(PdfApi, MULTINAV_PDFAPI_FUNCTIONS);

/// libcairo (PDF surface, FreeType fonts) and libfreetype, opened on the first PDF.
const PdfApi& pdf_api() {
#define MULTINAV_BIND(name) \
  bind_symbol(a.name, std::string_view(#name).starts_with("FT_") ? ft : cairo, #name, what);
  return library_api<PdfApi>({"libcairo.so.2", "libcairo.so"}, "cairo (PDF output)", "libcairo2",
                             [](PdfApi& a, void* cairo, const char* what) {
                               void* ft = open_library({"libfreetype.so.6", "libfreetype.so"},
                                                       "FreeType (PDF fonts)", "libfreetype6");
                               MULTINAV_PDFAPI_FUNCTIONS(MULTINAV_BIND)
                             });
#undef MULTINAV_BIND
}

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void source(cairo_t* cr, Rgba c) {
  pdf_api().cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, c.a / 255.0);
}

void stroke_with(cairo_t* cr, const Stroke& s, float length) {
  source(cr, s.colour);
  pdf_api().cairo_set_line_width(cr, s.width);
  if (!draw_dashed(s, length)) {
    pdf_api().cairo_set_dash(cr, nullptr, 0, 0);
  } else {
    const bool dashed = s.dash == Dash::dashed;
    const double pattern[2] = {s.width * (dashed ? kDashOn : kDotOn),
                               s.width * (dashed ? kDashOff : kDotOff)};
    pdf_api().cairo_set_dash(cr, pattern, 2, 0);
  }
  pdf_api().cairo_stroke_preserve(cr);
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
  pdf_api().cairo_new_path(cr);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i == 0) {
      pdf_api().cairo_move_to(cr, coord(pts[i].x), coord(pts[i].y));
    } else {
      pdf_api().cairo_line_to(cr, coord(pts[i].x), coord(pts[i].y));
    }
  }
  if (closed) pdf_api().cairo_close_path(cr);
}

struct FtFont {
  std::vector<unsigned char> bytes;  // FreeType reads the file from here for the face's life
  FT_Library lib = nullptr;
  FT_Face face = nullptr;
  ~FtFont() {
    if (face) pdf_api().FT_Done_Face(face);
    if (lib) pdf_api().FT_Done_FreeType(lib);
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
  cairo_surface_t* surface =
      pdf_api().cairo_pdf_surface_create_for_stream(append, &out, w_pt, h_pt);
  // A fixed date keeps the file the same for the same report.
  pdf_api().cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE,
                                           "2000-01-01T00:00:00Z");
  pdf_api().cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "multinav");
  cairo_t* cr = pdf_api().cairo_create(surface);

  // The font: the same bytes the raster draws with.
  cairo_font_face_t* face = nullptr;
  auto ft = std::make_unique<FtFont>();
  ft->bytes = font.bytes();
  if (pdf_api().FT_Init_FreeType(&ft->lib) == 0 &&
      pdf_api().FT_New_Memory_Face(ft->lib, ft->bytes.data(),
                                   static_cast<FT_Long>(ft->bytes.size()), 0, &ft->face) == 0) {
    face = pdf_api().cairo_ft_font_face_create_for_ft_face(ft->face, 0);
    if (pdf_api().cairo_font_face_set_user_data(face, &kFtKey, ft.get(), free_ft) ==
        CAIRO_STATUS_SUCCESS) {
      ft.release();
    }
    pdf_api().cairo_set_font_face(cr, face);
  }
  cairo_font_options_t* fo = pdf_api().cairo_font_options_create();
  pdf_api().cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  pdf_api().cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  pdf_api().cairo_set_font_options(cr, fo);

  pdf_api().cairo_scale(cr, 1.0 / px_per_pt, 1.0 / px_per_pt);
  pdf_api().cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  pdf_api().cairo_set_miter_limit(cr, 4.0);
  pdf_api().cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  source(cr, list.background);
  pdf_api().cairo_rectangle(cr, 0, 0, list.width, list.height);
  pdf_api().cairo_fill(cr);

  for (const Command& c : list.commands) {
    if (!on_canvas(c, list)) continue;
    if (const auto* pl = std::get_if<PolylineCmd>(&c)) {
      if (pl->points.size() < 2) continue;
      path(cr, pl->points, pl->closed);
      stroke_with(cr, pl->stroke, length_of(pl->points));
    } else if (const auto* ci = std::get_if<CircleCmd>(&c)) {
      pdf_api().cairo_new_path(cr);
      pdf_api().cairo_arc(cr, coord(ci->centre.x), coord(ci->centre.y),
                          std::max(0.0, coord(ci->radius)), 0, 2 * M_PI);
      pdf_api().cairo_close_path(cr);
      if (ci->fill) {
        source(cr, *ci->fill);
        pdf_api().cairo_fill_preserve(cr);
      }
      if (ci->stroke) stroke_with(cr, *ci->stroke, 2 * static_cast<float>(M_PI) * ci->radius);
    } else if (const auto* po = std::get_if<PolygonCmd>(&c)) {
      if (po->points.size() < 3) continue;
      path(cr, po->points, true);
      if (po->fill) {
        source(cr, *po->fill);
        pdf_api().cairo_fill_preserve(cr);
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
      pdf_api().cairo_save(cr);
      pdf_api().cairo_translate(cr, coord(tx->pos.x), coord(tx->pos.y));
      if (tx->vertical) pdf_api().cairo_rotate(cr, -M_PI / 2);
      pdf_api().cairo_set_font_size(cr, tx->size_px);
      source(cr, tx->colour);
      pdf_api().cairo_move_to(cr, dx, 0);
      pdf_api().cairo_show_text(cr, text.c_str());
      pdf_api().cairo_restore(cr);
    }
    pdf_api().cairo_new_path(cr);
  }
  pdf_api().cairo_show_page(cr);
  const cairo_status_t status = pdf_api().cairo_status(cr);
  pdf_api().cairo_destroy(cr);
  pdf_api().cairo_surface_finish(surface);
  const cairo_status_t surface_status = pdf_api().cairo_surface_status(surface);
  pdf_api().cairo_surface_destroy(surface);
  if (face) pdf_api().cairo_font_face_destroy(face);
  pdf_api().cairo_font_options_destroy(fo);
  if (status != CAIRO_STATUS_SUCCESS || surface_status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(
        std::string("PDF output failed: ") +
        pdf_api().cairo_status_to_string(status != CAIRO_STATUS_SUCCESS ? status : surface_status));
  }
  return out;
}

}  // namespace multinav::render
