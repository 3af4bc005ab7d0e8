// PNG encoding: stb_image_write's row filters with zlib's deflate. stb's own deflate is several
// times slower than zlib at equal size, which matters for frame sequences; compiling the writer
// here (static, so it cannot clash with libstb's copy) lets us plug zlib in without touching
// stb's global compression-level variable.
#include <zlib.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "render/rasterizer.hpp"

namespace {

// Level 1: on these flat-coloured images within 2-7% of levels 3-6 in size, and the fastest.
constexpr int kZlibLevel = 1;

unsigned char* zlib_compress(unsigned char* data, int data_len, int* out_len, int /*quality*/) {
  uLongf bound = compressBound(static_cast<uLong>(data_len));
  auto* out = static_cast<unsigned char*>(std::malloc(bound));
  if (!out) return nullptr;
  if (compress2(out, &bound, data, static_cast<uLong>(data_len), kZlibLevel) != Z_OK) {
    std::free(out);
    return nullptr;
  }
  *out_len = static_cast<int>(bound);
  return out;
}

}  // namespace

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#define STBI_WRITE_NO_STDIO
#define STBIW_ZLIB_COMPRESS zlib_compress
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-variable"
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

namespace multinav::render {

std::string encode_png(const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    throw std::invalid_argument("encode_png: image size does not match its pixels");
  }
  int len = 0;
  unsigned char* png =
      stbi_write_png_to_mem(image.rgb.data(), image.width * 3, image.width, image.height, 3, &len);
  if (!png) throw std::runtime_error("PNG encoding failed (out of memory?)");
  std::string out(reinterpret_cast<const char*>(png), static_cast<std::size_t>(len));
  STBIW_FREE(png);
  return out;
}

}  // namespace multinav::render
