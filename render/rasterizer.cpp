#include "render/rasterizer.hpp"

// Function prototypes for the framebuffer-object entry points: libOSMesa exports the whole GL API
// itself (linking libGL as well would route calls to GLX's dispatch and break them silently).
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <stb/stb_truetype.h>

#include "render/dynlib.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>
#include <stdexcept>
#include <variant>

namespace multinav::render {
namespace {

// The entry points used here, resolved from the library on first use (render/dynlib.hpp).
#define MULTINAV_GLAPI_FUNCTIONS(X) \
  X(OSMesaCreateContextAttribs)     \
  X(OSMesaCreateContextExt)         \
  X(OSMesaDestroyContext)           \
  X(OSMesaMakeCurrent)              \
  X(glBindFramebuffer)              \
  X(glBindRenderbuffer)             \
  X(glBindTexture)                  \
  X(glBlendFunc)                    \
  X(glCheckFramebufferStatus)       \
  X(glClear)                        \
  X(glClearColor)                   \
  X(glColorPointer)                 \
  X(glDeleteFramebuffers)           \
  X(glDeleteRenderbuffers)          \
  X(glDeleteTextures)               \
  X(glDisable)                      \
  X(glDisableClientState)           \
  X(glDrawArrays)                   \
  X(glEnable)                       \
  X(glEnableClientState)            \
  X(glFramebufferRenderbuffer)      \
  X(glGenFramebuffers)              \
  X(glGenRenderbuffers)             \
  X(glGenTextures)                  \
  X(glGetError)                     \
  X(glLoadIdentity)                 \
  X(glMatrixMode)                   \
  X(glOrtho)                        \
  X(glPixelStorei)                  \
  X(glReadPixels)                   \
  X(glRenderbufferStorage)          \
  X(glTexCoordPointer)              \
  X(glTexEnvi)                      \
  X(glTexImage2D)                   \
  X(glTexParameteri)                \
  X(glVertexPointer)                \
  X(glViewport)

MULTINAV_LIBRARY_API(GlApi, MULTINAV_GLAPI_FUNCTIONS);

/// libOSMesa, opened on the first Rasterizer (it exports the whole GL API itself).
const GlApi& gl() {
#define MULTINAV_BIND(name) bind_symbol(a.name, h, #name, what);
  return library_api<GlApi>(
      {"libOSMesa.so.8", "libOSMesa.so"}, "the OSMesa off-screen renderer", "libosmesa6",
      [](GlApi& a, void* h, const char* what) { MULTINAV_GLAPI_FUNCTIONS(MULTINAV_BIND) });
#undef MULTINAV_BIND
}

struct Vertex {
  float x, y, u, v;
  std::uint8_t r, g, b, a;
};

/// Segments of a circle of `radius` px. Chords of about 4 px: the sagitta (about 2 / r px) is
/// under 0.1 px from r = 20 px up, and the triangle count is what drives llvmpipe's time.
int segments(float radius) {
  return std::clamp(static_cast<int>(std::ceil(2.0f * std::numbers::pi_v<float> * radius / 4.0f)),
                    16, 720);
}

/// An estimate of the vertices a command tessellates into at scale k (short for dashed strokes,
/// which VertexStream grows for): reserving the sum (up to
/// one batch) up front avoids growing a multi-megabyte buffer step by step (first-touch page
/// faults dominate otherwise), and a small drawing does not reserve a whole batch.
std::size_t vertex_estimate(const Command& c, float k) {
  constexpr std::size_t kPerSegment = 18;  // core + two feather quads
  if (const auto* p = std::get_if<PolylineCmd>(&c)) return (p->points.size() + 2) * kPerSegment;
  if (const auto* ci = std::get_if<CircleCmd>(&c)) {
    const auto n = static_cast<std::size_t>(
        segments(k * (ci->radius + (ci->stroke ? ci->stroke->width : 0.0f))));
    return n * ((ci->fill ? 9 : 0) + (ci->stroke ? kPerSegment + 2 : 0));
  }
  if (const auto* po = std::get_if<PolygonCmd>(&c))
    return (po->points.size() + 2) * (9 + kPerSegment);
  if (const auto* t = std::get_if<TextCmd>(&c)) return t->text.size() * 6;
  return 0;
}

/// The vertex buffer of one batch. Triangles are appended until it holds `batch` vertices (a
/// multiple of 3, so batches keep whole triangles), then `flush` draws them and the buffer is
/// emptied, keeping its capacity: memory is one batch however large the drawing (150,000 robots
/// with rings tessellate into ~10^8 vertices, gigabytes, which under a 4 GB address-space limit
/// did not fit: std::bad_alloc here, a crash inside llvmpipe in the report). The batches
/// split the display list exactly
/// where slicing one whole array would, so the image is the same.
class VertexStream {
 public:
  VertexStream(std::vector<Vertex>& buffer, std::size_t batch,
               std::function<void(const std::vector<Vertex>&)> flush)
      : buf_(buffer), batch_(batch), flush_(std::move(flush)) {}

  void triangle(const Vertex& a, const Vertex& b, const Vertex& c) {
    // Grown here, not by push_back's doubling, so that it never holds more than a batch (a
    // command's vertex estimate can fall short: dashed strokes).
    if (buf_.size() + 3 > buf_.capacity()) {
      buf_.reserve(std::min(batch_, std::max<std::size_t>(3 * 1024, 2 * buf_.capacity())));
    }
    buf_.push_back(a);
    buf_.push_back(b);
    buf_.push_back(c);
    if (buf_.size() >= batch_) finish();
  }
  /// Draws what is left (the last, partial batch).
  void finish() {
    if (buf_.empty()) return;
    flush_(buf_);
    buf_.clear();
  }

 private:
  std::vector<Vertex>& buf_;
  std::size_t batch_;
  std::function<void(const std::vector<Vertex>&)> flush_;
};

/// Collects triangles; every shape is in (already scaled) pixel coordinates, y down.
///
/// Antialiasing is analytic: every edge gets a `feather`-wide band (one output pixel) whose alpha
/// ramps from the shape's alpha to zero, and lines thinner than the band are drawn at its width
/// with proportionally lower alpha. That is what cairo or Skia do; it looks as smooth as 16x
/// multisampling, while llvmpipe's multisampled framebuffers cost several times the whole frame.
class Tessellator {
 public:
  Tessellator(VertexStream& out, float white_u, float white_v, float feather)
      : out_(out), wu_(white_u), wv_(white_v), f_(feather) {}

  void polyline(const std::vector<Point>& pts_in, const Stroke& s, bool closed) {
    std::vector<Point> pts = dedupe(pts_in, closed);
    if (pts.size() < 2 || s.width <= 0.0f) return;
    float length = 0.0f;
    for (std::size_t i = 1; i < pts.size(); ++i) {
      length += std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);
    }
    if (!draw_dashed(s, length)) {
      solid(pts, s.width, s.colour, closed);
      return;
    }
    if (closed) pts.push_back(pts.front());
    const float on = s.width * (s.dash == Dash::dashed ? kDashOn : kDotOn);
    const float off = s.width * (s.dash == Dash::dashed ? kDashOff : kDotOff);
    // Walk along the polyline, cutting it into dash pieces that keep their interior corners.
    std::vector<Point> piece{pts[0]};
    bool drawing = true;
    float left = on;  // length left in the current dash or gap
    for (std::size_t i = 1; i < pts.size(); ++i) {
      Point a = pts[i - 1];
      const Point b = pts[i];
      float seg = std::hypot(b.x - a.x, b.y - a.y);
      while (seg > left) {
        const float f = left / seg;
        const Point m{a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f};
        if (drawing) {
          piece.push_back(m);
          solid(dedupe(piece, false), s.width, s.colour, false);
          piece.clear();
        } else {
          piece = {m};
        }
        drawing = !drawing;
        seg -= left;
        a = m;
        left = drawing ? on : off;
      }
      left -= seg;
      if (drawing) piece.push_back(b);
    }
    if (drawing && piece.size() >= 2) solid(dedupe(piece, false), s.width, s.colour, false);
  }

  void circle(const CircleCmd& c) {
    const float full = 2.0f * std::numbers::pi_v<float>;
    const int n = segments(c.radius + (c.stroke ? c.stroke->width : 0.0f));
    if (c.fill) {
      Rgba col = *c.fill;
      // Disks smaller than the feather band keep their total coverage.
      if (c.radius < f_)
        col.a = static_cast<std::uint8_t>(col.a * (c.radius / f_) * (c.radius / f_));
      const float r_in = std::max(0.0f, c.radius - f_ / 2),
                  r_out = std::max(c.radius, f_ / 2) + f_ / 2;
      for (int i = 0; i < n; ++i) {
        tri(c.centre, col, on_circle(c.centre, r_in, angle(i, n)), col,
            on_circle(c.centre, r_in, angle(i + 1, n)), col);
      }
      ring(c.centre, r_in, col, r_out, clear(col), 0.0f, full, n);
    }
    if (c.stroke && c.stroke->width > 0.0f) {
      // Copies, not a structured binding: clang before 16 cannot capture bindings in a lambda.
      const Band stroke_band = band(c.stroke->width, c.stroke->colour);
      const Rgba col = stroke_band.colour;
      const float hin = stroke_band.hin, hout = stroke_band.hout;
      auto stroke_arc = [&](float a0, float a1, int m) {
        const float r0 = std::max(0.0f, c.radius - hout), r1 = std::max(0.0f, c.radius - hin);
        ring(c.centre, r0, clear(col), r1, col, a0, a1, m);
        if (hin > 0) ring(c.centre, r1, col, c.radius + hin, col, a0, a1, m);
        ring(c.centre, c.radius + hin, col, c.radius + hout, clear(col), a0, a1, m);
      };
      if (!draw_dashed(*c.stroke, full * c.radius)) {
        stroke_arc(0.0f, full, n);
      } else {
        const bool dashed = c.stroke->dash == Dash::dashed;
        const float on = c.stroke->width * (dashed ? kDashOn : kDotOn) / c.radius;
        const float off = c.stroke->width * (dashed ? kDashOff : kDotOff) / c.radius;
        for (float a = 0.0f; a < full; a += on + off) {
          const float b = std::min(full, a + on);
          stroke_arc(a, b, std::max(2, static_cast<int>(std::ceil(n * (b - a) / full))));
        }
      }
    }
  }

  void polygon(const PolygonCmd& p) {
    const std::vector<Point> pts = dedupe(p.points, true);
    if (p.fill && pts.size() >= 3) {
      // Convex: inset by half the feather band for the solid fan, outset by half for the ramp.
      float area = 0.0f;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const Point& a = pts[i];
        const Point& b = pts[(i + 1) % pts.size()];
        area += a.x * b.y - b.x * a.y;
      }
      const float out = area > 0 ? -1.0f : 1.0f;  // left normals point inwards when area > 0
      const Rgba col = *p.fill;
      const Miter m = miter(pts, true);
      const std::size_t n = pts.size();
      for (std::size_t i = 1; i + 1 < n; ++i) {
        tri(m.at(pts, 0, -out * f_ / 2), col, m.at(pts, i, -out * f_ / 2), col,
            m.at(pts, i + 1, -out * f_ / 2), col);
      }
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t j = (i + 1) % n;
        quad(m.at(pts, i, -out * f_ / 2), col, m.at(pts, j, -out * f_ / 2), col,
             m.at(pts, j, out * f_ / 2), clear(col), m.at(pts, i, out * f_ / 2), clear(col));
      }
    }
    if (p.stroke) polyline(p.points, *p.stroke, true);
  }

 private:
  struct Band {
    Rgba colour;
    float hin, hout;  // half-widths of the solid core and of the outer end of the ramp
  };

  /// Per-vertex miter directions and lengths of a polyline.
  struct Miter {
    std::vector<Point> dir;
    std::vector<float> len;  // 1 / cos(half the turn), clamped (miter limit 4)
    Point at(const std::vector<Point>& p, std::size_t i, float d) const {
      return {p[i].x + dir[i].x * d * len[i], p[i].y + dir[i].y * d * len[i]};
    }
  };

  static Rgba clear(Rgba c) { return {c.r, c.g, c.b, 0}; }

  Band band(float width, Rgba col) const {
    const float w = std::max(width, f_);
    col.a = static_cast<std::uint8_t>(std::lround(col.a * (width / w)));
    return {col, w / 2 - f_ / 2, w / 2 + f_ / 2};
  }

  Vertex vertex(Point p, Rgba c) const { return {p.x, p.y, wu_, wv_, c.r, c.g, c.b, c.a}; }
  void tri(Point a, Rgba ca, Point b, Rgba cb, Point c, Rgba cc) {
    out_.triangle(vertex(a, ca), vertex(b, cb), vertex(c, cc));
  }
  void quad(Point a, Rgba ca, Point b, Rgba cb, Point c, Rgba cc, Point d, Rgba cd) {
    tri(a, ca, b, cb, c, cc);
    tri(a, ca, c, cc, d, cd);
  }

  static std::vector<Point> dedupe(const std::vector<Point>& in, bool closed) {
    std::vector<Point> out;
    out.reserve(in.size());
    for (const Point& p : in) {
      if (out.empty() || std::hypot(p.x - out.back().x, p.y - out.back().y) > 1e-3f) {
        out.push_back(p);
      }
    }
    if (closed && out.size() > 2 &&
        std::hypot(out.front().x - out.back().x, out.front().y - out.back().y) <= 1e-3f) {
      out.pop_back();
    }
    return out;
  }

  static Miter miter(const std::vector<Point>& p, bool closed) {
    const std::size_t n = p.size();
    auto normal = [&](std::size_t i, std::size_t j) {
      const float dx = p[j].x - p[i].x, dy = p[j].y - p[i].y;
      const float len = std::hypot(dx, dy);
      return Point{-dy / len, dx / len};
    };
    Miter m;
    m.dir.resize(n);
    m.len.assign(n, 1.0f);
    for (std::size_t i = 0; i < n; ++i) {
      const bool has_prev = closed || i > 0;
      const bool has_next = closed || i + 1 < n;
      if (has_prev && has_next) {
        const Point n0 = normal((i + n - 1) % n, i);
        const Point n1 = normal(i, (i + 1) % n);
        Point d{n0.x + n1.x, n0.y + n1.y};
        const float dl = std::hypot(d.x, d.y);
        d = dl < 1e-4f ? n1 : Point{d.x / dl, d.y / dl};  // full reversal: no miter
        m.dir[i] = d;
        m.len[i] = 1.0f / std::max(0.25f, d.x * n1.x + d.y * n1.y);
      } else {
        m.dir[i] = has_next ? normal(i, i + 1) : normal(i - 1, i);
      }
    }
    return m;
  }

  /// A thick polyline as quad strips with mitred joins (no overlapping triangles, so translucent
  /// strokes stay even): a solid core and a feather band on either side.
  void solid(const std::vector<Point>& p, float width, Rgba colour, bool closed) {
    const std::size_t n = p.size();
    if (n < 2) return;
    const auto [col, hin, hout] = band(width, colour);
    const Rgba c0 = clear(col);
    const Miter m = miter(p, closed);
    const std::size_t segs = closed ? n : n - 1;
    for (std::size_t i = 0; i < segs; ++i) {
      const std::size_t j = (i + 1) % n;
      if (hin > 0) {
        quad(m.at(p, i, hin), col, m.at(p, j, hin), col, m.at(p, j, -hin), col, m.at(p, i, -hin),
             col);
      }
      quad(m.at(p, i, hout), c0, m.at(p, j, hout), c0, m.at(p, j, hin), col, m.at(p, i, hin), col);
      quad(m.at(p, i, -hin), col, m.at(p, j, -hin), col, m.at(p, j, -hout), c0, m.at(p, i, -hout),
           c0);
    }
  }

  static float angle(int i, int n) { return 2.0f * std::numbers::pi_v<float> * i / n; }
  static Point on_circle(Point c, float r, float a) {
    return {c.x + r * std::cos(a), c.y + r * std::sin(a)};
  }
  void ring(Point c, float r0, Rgba c_r0, float r1, Rgba c_r1, float a0, float a1, int n) {
    if (r1 <= r0) return;
    for (int i = 0; i < n; ++i) {
      const float t0 = a0 + (a1 - a0) * i / n, t1 = a0 + (a1 - a0) * (i + 1) / n;
      quad(on_circle(c, r1, t0), c_r1, on_circle(c, r1, t1), c_r1, on_circle(c, r0, t1), c_r0,
           on_circle(c, r0, t0), c_r0);
    }
  }

  VertexStream& out_;
  float wu_, wv_;
  float f_;  // feather band width [px]
};

/// Throws std::runtime_error naming `doing` when GL has flagged an error since the last check.
/// GL keeps one flag per kind of error: all are read, so none is left to be blamed on a later call.
void check_gl(const std::string& doing) {
  GLenum first = GL_NO_ERROR;
  bool out_of_memory = false;
  for (int i = 0; i < 8; ++i) {
    const GLenum err = gl().glGetError();
    if (err == GL_NO_ERROR) break;
    if (first == GL_NO_ERROR) first = err;
    out_of_memory = out_of_memory || err == GL_OUT_OF_MEMORY;
  }
  if (first == GL_NO_ERROR) return;
  if (out_of_memory) {
    throw std::runtime_error("OpenGL (Mesa llvmpipe): out of memory " + doing +
                             "; the drawing needs more memory than the process may use");
  }
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(first));
  throw std::runtime_error("OpenGL error " + std::string(code) + " " + doing);
}

/// Glyph sizes are keyed by quarter pixels so that equal sizes share one packed range.
int size_key(float size_px) {
  return std::max(4, static_cast<int>(std::lround(size_px * 4.0f)));
}

}  // namespace

struct Rasterizer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> dummy = std::vector<std::uint8_t>(16 * 16 * 4);
  // Framebuffer object for the current render size (OSMesa's own buffer stays 16x16: the
  // framebuffer object sets the size, up to GL_MAX_RENDERBUFFER_SIZE).
  int fb_w = 0, fb_h = 0;
  GLuint fbo = 0, colour_rb = 0;

  // Glyph atlas: packed glyphs per size key, for the font it was baked from.
  const Font* atlas_font = nullptr;
  std::map<int, std::vector<stbtt_packedchar>> glyphs;
  int atlas_w = 0, atlas_h = 0;
  GLuint atlas_tex = 0;
  float white_u = 0.0f, white_v = 0.0f;
  std::size_t batch_vertices = kMaxBatchVertices;

  std::vector<Vertex> vertices;   // one batch (VertexStream)
  std::size_t peak_vertices = 0;  // largest capacity of `vertices` so far
  std::vector<std::uint8_t> readback;

  void make_current() {
    if (!gl().OSMesaMakeCurrent(ctx, dummy.data(), GL_UNSIGNED_BYTE, 16, 16)) {
      throw std::runtime_error("OSMesa: cannot make the rendering context current");
    }
  }

  void free_framebuffers() {
    if (fbo) gl().glDeleteFramebuffers(1, &fbo);
    if (colour_rb) gl().glDeleteRenderbuffers(1, &colour_rb);
    fbo = colour_rb = 0;
    fb_w = fb_h = 0;
  }

  void ensure_framebuffer(int w, int h) {
    if (w == fb_w && h == fb_h) return;
    free_framebuffers();
    gl().glGenFramebuffers(1, &fbo);
    gl().glGenRenderbuffers(1, &colour_rb);
    gl().glBindRenderbuffer(GL_RENDERBUFFER, colour_rb);
    gl().glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    gl().glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl().glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                   colour_rb);
    if (gl().glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      free_framebuffers();
      throw std::runtime_error("OSMesa: cannot create a " + std::to_string(w) + "x" +
                               std::to_string(h) + " framebuffer");
    }
    fb_w = w;
    fb_h = h;
  }

  /// Bakes every size in `keys` (plus the ones already baked) into one alpha texture.
  void ensure_atlas(const Font& font, const std::vector<int>& keys) {
    bool missing = atlas_font != &font || atlas_tex == 0;
    for (int k : keys) missing = missing || !glyphs.count(k);
    if (!missing) return;
    std::vector<int> all;
    if (atlas_font == &font) {
      for (const auto& [k, v] : glyphs) all.push_back(k);
    }
    for (int k : keys) {
      if (std::find(all.begin(), all.end(), k) == all.end()) all.push_back(k);
    }
    std::sort(all.begin(), all.end());
    const auto& set = Font::charset();
    std::vector<int> cps(set.begin(), set.end());
    // A strip of white rows under the packed area: untextured shapes sample it.
    constexpr int kWhiteRows = 4;
    for (int side = 256;; side *= 2) {
      if (side > 8192) throw std::runtime_error("glyph atlas too large (text sizes too big)");
      std::vector<std::uint8_t> pixels(static_cast<std::size_t>(side) * side, 0);
      stbtt_pack_context pc;
      if (!stbtt_PackBegin(&pc, pixels.data(), side, side - kWhiteRows, side, 1, nullptr)) {
        throw std::runtime_error("stb_truetype: cannot start packing glyphs");
      }
      std::map<int, std::vector<stbtt_packedchar>> packed;
      std::vector<stbtt_pack_range> ranges;
      for (int k : all) {
        auto& chars = packed[k];
        chars.resize(cps.size());
        stbtt_pack_range r{};
        // Em size (STBTT_POINT_SIZE), the same scale Font::text_width measures with.
        r.font_size = STBTT_POINT_SIZE(static_cast<float>(k) / 4.0f);
        r.array_of_unicode_codepoints = cps.data();
        r.num_chars = static_cast<int>(cps.size());
        r.chardata_for_range = chars.data();
        ranges.push_back(r);
      }
      const int ok = stbtt_PackFontRanges(&pc, font.bytes().data(), 0, ranges.data(),
                                          static_cast<int>(ranges.size()));
      stbtt_PackEnd(&pc);
      if (!ok) continue;
      std::fill(pixels.end() - static_cast<std::ptrdiff_t>(kWhiteRows) * side, pixels.end(), 255);
      if (!atlas_tex) gl().glGenTextures(1, &atlas_tex);
      gl().glBindTexture(GL_TEXTURE_2D, atlas_tex);
      gl().glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      gl().glTexImage2D(GL_TEXTURE_2D, 0, GL_ALPHA8, side, side, 0, GL_ALPHA, GL_UNSIGNED_BYTE,
                        pixels.data());
      // Nearest: glyph quads are snapped to whole pixels, so texels map 1:1 onto pixels.
      gl().glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      gl().glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      gl().glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      gl().glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      glyphs = std::move(packed);
      atlas_w = atlas_h = side;
      atlas_font = &font;
      white_u = 2.5f / static_cast<float>(side);
      white_v = (static_cast<float>(side) - kWhiteRows / 2.0f) / static_cast<float>(side);
      return;
    }
  }

  void text(const TextCmd& t, float k, const Font& font, VertexStream& out) {
    const float size = t.size_px * k;
    const auto it = glyphs.find(size_key(size));
    if (it == glyphs.end()) return;
    const auto& set = Font::charset();
    const auto* info = static_cast<const stbtt_fontinfo*>(font.info());
    const float scale =
        stbtt_ScaleForMappingEmToPixels(info, 1.0f) * (static_cast<float>(size_key(size)) / 4.0f);
    const float width = font.text_width(t.text, static_cast<float>(size_key(size)) / 4.0f);
    float x = t.anchor == Anchor::left ? 0.0f : t.anchor == Anchor::centre ? -width / 2 : -width;
    // Snap the baseline origin to whole pixels so glyph texels land exactly on pixels.
    const float ox = std::round(t.pos.x * k), oy = std::round(t.pos.y * k);
    x = std::round(x);
    float y = 0.0f;
    char32_t prev = 0;
    const Rgba c = t.colour;
    for (char32_t cp : decode_utf8(t.text)) {
      auto pos = std::lower_bound(set.begin(), set.end(), cp);
      if (pos == set.end() || *pos != cp) {
        cp = '?';
        pos = std::lower_bound(set.begin(), set.end(), cp);
      }
      if (prev) {
        x += scale * static_cast<float>(stbtt_GetCodepointKernAdvance(info, static_cast<int>(prev),
                                                                      static_cast<int>(cp)));
      }
      prev = cp;
      stbtt_aligned_quad q;
      stbtt_GetPackedQuad(it->second.data(), atlas_w, atlas_h, static_cast<int>(pos - set.begin()),
                          &x, &y, &q, 1);
      auto put = [&](float lx, float ly, float u, float v) {
        const Point p = t.vertical ? Point{ox + ly, oy - lx} : Point{ox + lx, oy + ly};
        return Vertex{p.x, p.y, u, v, c.r, c.g, c.b, c.a};
      };
      out.triangle(put(q.x0, q.y0, q.s0, q.t0), put(q.x1, q.y0, q.s1, q.t0),
                   put(q.x1, q.y1, q.s1, q.t1));
      out.triangle(put(q.x0, q.y0, q.s0, q.t0), put(q.x1, q.y1, q.s1, q.t1),
                   put(q.x0, q.y1, q.s0, q.t1));
    }
  }
};

Rasterizer::Rasterizer() : impl_(std::make_unique<Impl>()) {
  // Compatibility profile: fixed-function vertex arrays and texturing need no shaders.
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_COMPAT_PROFILE,
                         0};
  impl_->ctx = gl().OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->ctx) impl_->ctx = gl().OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
  if (!impl_->ctx) throw std::runtime_error("OSMesa: cannot create an off-screen GL context");
  impl_->make_current();
}

Rasterizer::~Rasterizer() {
  if (impl_->ctx) {
    if (gl().OSMesaMakeCurrent(impl_->ctx, impl_->dummy.data(), GL_UNSIGNED_BYTE, 16, 16)) {
      impl_->free_framebuffers();
      if (impl_->atlas_tex) gl().glDeleteTextures(1, &impl_->atlas_tex);
    }
    gl().OSMesaDestroyContext(impl_->ctx);
  }
}

std::vector<VertexRange> vertex_batches(std::size_t vertices, std::size_t max_batch) {
  const std::size_t batch = whole_triangle_batch(max_batch);
  std::vector<VertexRange> out;
  for (std::size_t first = 0; first < vertices; first += batch) {
    out.push_back({first, std::min(batch, vertices - first)});
  }
  return out;
}

void Rasterizer::set_batch_vertices(std::size_t max_batch) {
  impl_->batch_vertices = std::clamp<std::size_t>(max_batch, 3, kMaxBatchVertices);
}

std::size_t Rasterizer::peak_vertex_buffer() const {
  return impl_->peak_vertices;
}

namespace {

/// GL state for drawing a w x h image into `fbo` with the glyph atlas bound, cleared to `bg`.
void begin_image(GLuint fbo, GLuint atlas_tex, int w, int h, Rgba bg) {
  gl().glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  gl().glViewport(0, 0, w, h);
  gl().glMatrixMode(GL_PROJECTION);
  gl().glLoadIdentity();
  // Display-list y runs down. Mapping y = 0 to GL's first (bottom) row makes glReadPixels return
  // the rows top first, so the image needs no flip.
  gl().glOrtho(0.0, w, 0.0, h, -1.0, 1.0);
  gl().glMatrixMode(GL_MODELVIEW);
  gl().glLoadIdentity();
  gl().glDisable(GL_DEPTH_TEST);
  gl().glDisable(GL_CULL_FACE);
  gl().glEnable(GL_BLEND);
  gl().glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl().glEnable(GL_TEXTURE_2D);
  gl().glBindTexture(GL_TEXTURE_2D, atlas_tex);
  gl().glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
  gl().glClearColor(bg.r / 255.0f, bg.g / 255.0f, bg.b / 255.0f, 1.0f);
  gl().glClear(GL_COLOR_BUFFER_BIT);
  // The framebuffer's storage is allocated by now: a failure there is reported as itself, not
  // blamed on the first draw.
  check_gl("setting up a " + std::to_string(w) + "x" + std::to_string(h) + " framebuffer");
}

/// The width x height image read back from the framebuffer, each k x k block of its pixels
/// box-filtered to one (`readback` holds them).
Image read_image(int width, int height, int k, std::vector<std::uint8_t>& readback) {
  gl().glPixelStorei(GL_PACK_ALIGNMENT, 1);
  Image img;
  img.width = width;
  img.height = height;
  img.rgb.resize(static_cast<std::size_t>(img.width) * img.height * 3);
  const int w = width * k, h = height * k;
  if (k == 1) {
    gl().glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, img.rgb.data());
    check_gl("reading the image back");
    return img;
  }
  readback.resize(static_cast<std::size_t>(w) * h * 4);
  gl().glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, readback.data());
  check_gl("reading the image back");
  // Box-filter k x k blocks.
  const int kk = k * k;
  for (int y = 0; y < img.height; ++y) {
    std::uint8_t* dst = img.rgb.data() + static_cast<std::size_t>(y) * img.width * 3;
    for (int x = 0; x < img.width; ++x) {
      int sum[3] = {0, 0, 0};
      for (int dy = 0; dy < k; ++dy) {
        const int gl_row = y * k + dy;
        const std::uint8_t* src =
            readback.data() + (static_cast<std::size_t>(gl_row) * w + x * k) * 4;
        for (int dx = 0; dx < k; ++dx) {
          sum[0] += src[dx * 4];
          sum[1] += src[dx * 4 + 1];
          sum[2] += src[dx * 4 + 2];
        }
      }
      for (int ch = 0; ch < 3; ++ch)
        dst[x * 3 + ch] = static_cast<std::uint8_t>((sum[ch] + kk / 2) / kk);
    }
  }
  return img;
}

}  // namespace

Image Rasterizer::draw(const DisplayList& list, const Font& font, int supersample) {
  Impl& m = *impl_;
  if (list.width <= 0 || list.height <= 0) throw std::invalid_argument("empty image size");
  // Supersampling multiplies memory by k^2: keep the render buffer within 8192^2 pixels.
  int k = std::clamp(supersample, 1, 4);
  while (k > 1 && static_cast<double>(list.width) * k * list.height * k > 8192.0 * 8192.0) --k;
  const int w = list.width * k, h = list.height * k;

  m.make_current();
  m.ensure_framebuffer(w, h);

  std::vector<int> keys;
  for (const Command& c : list.commands) {
    if (const auto* t = std::get_if<TextCmd>(&c)) keys.push_back(size_key(t->size_px * k));
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  m.ensure_atlas(font, keys);

  begin_image(m.fbo, m.atlas_tex, w, h, list.background);

  const std::size_t batch = whole_triangle_batch(m.batch_vertices);
  std::size_t estimate = 0;
  for (const Command& c : list.commands) {
    if (on_canvas(c, list)) estimate += vertex_estimate(c, static_cast<float>(k));
  }
  // A buffer left larger by an earlier, larger batch size is given back first.
  if (m.vertices.capacity() > batch) std::vector<Vertex>().swap(m.vertices);
  m.vertices.clear();
  m.vertices.reserve(std::min(estimate, batch));

  struct ClientArrays {
    ClientArrays() {
      gl().glEnableClientState(GL_VERTEX_ARRAY);
      gl().glEnableClientState(GL_TEXTURE_COORD_ARRAY);
      gl().glEnableClientState(GL_COLOR_ARRAY);
    }
    ~ClientArrays() {
      gl().glDisableClientState(GL_VERTEX_ARRAY);
      gl().glDisableClientState(GL_TEXTURE_COORD_ARRAY);
      gl().glDisableClientState(GL_COLOR_ARRAY);
    }
    ClientArrays(const ClientArrays&) = delete;
    ClientArrays& operator=(const ClientArrays&) = delete;
  } arrays;
  std::size_t batches = 0;
  // One draw call per batch: llvmpipe's vertex fetch indexes with 32-bit byte offsets, so one
  // call over ~10^8 vertices (150,000 robots) crashes inside its JIT; and llvmpipe is slow with
  // many small calls, so batches are large.
  VertexStream stream(m.vertices, batch, [&](const std::vector<Vertex>& v) {
    m.peak_vertices = std::max(m.peak_vertices, v.capacity());
    const auto* base = reinterpret_cast<const std::uint8_t*>(v.data());
    gl().glVertexPointer(2, GL_FLOAT, sizeof(Vertex), base + offsetof(Vertex, x));
    gl().glTexCoordPointer(2, GL_FLOAT, sizeof(Vertex), base + offsetof(Vertex, u));
    gl().glColorPointer(4, GL_UNSIGNED_BYTE, sizeof(Vertex), base + offsetof(Vertex, r));
    gl().glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(v.size()));
    ++batches;
    // Mesa flags GL_OUT_OF_MEMORY for buffers it cannot get; drawing on would draw an image
    // with shapes missing, so the error ends the render (no output file is written).
    check_gl("drawing batch " + std::to_string(batches) + " (" + std::to_string(v.size()) +
             " vertices)");
  });

  // Tessellate in display-list order (painter's algorithm), drawing every full batch.
  Tessellator tess(stream, m.white_u, m.white_v, static_cast<float>(k));
  const float kf = static_cast<float>(k);
  auto sc = [kf](Point p) { return Point{p.x * kf, p.y * kf}; };
  auto scs = [kf](Stroke s) {
    s.width *= kf;
    return s;
  };
  for (const Command& c : list.commands) {
    if (!on_canvas(c, list)) continue;
    if (const auto* pl = std::get_if<PolylineCmd>(&c)) {
      std::vector<Point> pts;
      pts.reserve(pl->points.size());
      for (const Point& p : pl->points) pts.push_back(sc(p));
      tess.polyline(pts, scs(pl->stroke), pl->closed);
    } else if (const auto* ci = std::get_if<CircleCmd>(&c)) {
      CircleCmd s = *ci;
      s.centre = sc(s.centre);
      s.radius *= kf;
      if (s.stroke) s.stroke = scs(*s.stroke);
      tess.circle(s);
    } else if (const auto* po = std::get_if<PolygonCmd>(&c)) {
      PolygonCmd s = *po;
      for (Point& p : s.points) p = sc(p);
      if (s.stroke) s.stroke = scs(*s.stroke);
      tess.polygon(s);
    } else if (const auto* tx = std::get_if<TextCmd>(&c)) {
      m.text(*tx, kf, font, stream);
    }
  }
  stream.finish();
  m.peak_vertices = std::max(m.peak_vertices, m.vertices.capacity());
  return read_image(list.width, list.height, k, m.readback);
}

}  // namespace multinav::render
