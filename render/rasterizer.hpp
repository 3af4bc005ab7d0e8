// Off-screen rasterization of a DisplayList with OSMesa (Mesa's llvmpipe), and PNG encoding.
// The list is tessellated into triangles (untextured shapes sample a white texel of the glyph
// atlas) that are drawn as they are made, in batches of up to kMaxBatchVertices per glDrawArrays:
// llvmpipe is slow with many small draw calls, and the batches bound memory to one batch however
// large the drawing. Antialiasing is analytic (one-pixel alpha ramps along every edge, see the
// Tessellator), optionally on top of supersampling (render k times larger, then box-filter down).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/display_list.hpp"
#include "render/font.hpp"

namespace multinav::render {

/// An 8-bit RGB image, top row first.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;

  Rgba at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                           static_cast<std::size_t>(x)) *
                          3;
    return {rgb[i], rgb[i + 1], rgb[i + 2], 255};
  }
};

/// Most vertices one draw call gets (a multiple of 3): larger arrays are drawn in batches, since
/// llvmpipe's vertex fetch overflows a 32-bit byte offset beyond ~10^8 vertices (20-byte vertices).
/// 2^22 vertices are 80 MiB, far inside that, and few enough calls not to cost time.
inline constexpr std::size_t kMaxBatchVertices = (std::size_t{1} << 22) / 3 * 3;

/// The vertices of one draw call for a batch limit of `max_batch`: rounded down to whole
/// triangles, at least one triangle.
inline std::size_t whole_triangle_batch(std::size_t max_batch) {
  return max_batch < 3 ? 3 : max_batch / 3 * 3;
}

struct VertexRange {
  std::size_t first = 0, count = 0;
};
/// `vertices` split into consecutive ranges of at most `max_batch` (rounded down to whole
/// triangles, at least one triangle) vertices: the draw calls Rasterizer::draw makes for a
/// drawing of that many vertices.
std::vector<VertexRange> vertex_batches(std::size_t vertices, std::size_t max_batch);

/// Owns one OSMesa context, its framebuffers and the glyph atlas; reuse it across frames (context
/// creation and atlas baking are the expensive parts). Not thread-safe; one per thread.
class Rasterizer {
 public:
  /// Throws std::runtime_error when OSMesa cannot create a context.
  Rasterizer();
  ~Rasterizer();
  Rasterizer(const Rasterizer&) = delete;
  Rasterizer& operator=(const Rasterizer&) = delete;

  /// Draws `list` at its size. `supersample` in [1, 4]: render that many times larger and
  /// box-filter down (lowered automatically for very large images to bound memory).
  /// Throws std::runtime_error when GL reports an error (GL_OUT_OF_MEMORY: Mesa could not
  /// allocate a draw's buffers); no image is returned then.
  Image draw(const DisplayList& list, const Font& font, int supersample = 1);
  /// Lowers the batch size (tests: a drawing split into many batches looks the same).
  void set_batch_vertices(std::size_t max_batch);
  /// The largest the vertex buffer has been over this rasterizer's draws, in vertices (of 20
  /// bytes): at most one batch. For tests and memory accounting.
  std::size_t peak_vertex_buffer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// PNG bytes of `image` (stb_image_write's filters, zlib at a fast fixed level: deterministic).
std::string encode_png(const Image& image);

}  // namespace multinav::render
