// The TrueType font used for every label (DejaVu Sans), loaded once and shared by layout (text
// widths) and rasterization (glyph atlas). Loading fails with a message saying how to install it.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace multinav::render {

/// Decodes UTF-8 into code points; invalid bytes become U+FFFD.
std::vector<char32_t> decode_utf8(std::string_view text);

class Font {
 public:
  /// Loads `path`, or DejaVu Sans from the usual system folders when `path` is empty. Throws
  /// multinav::FileError (with the package to install) when the font is missing or unreadable.
  explicit Font(const std::string& path = "");
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  /// Advance width of a line of text at `size_px` (em height in pixels), kerning included.
  float text_width(std::string_view utf8, float size_px) const;
  /// Height of capital letters above the baseline at `size_px` (to centre text vertically).
  float cap_height(float size_px) const;
  /// The font file's bytes and the file it came from.
  const std::vector<unsigned char>& bytes() const;
  const std::string& path() const;
  /// Opaque stb_truetype font info (stbtt_fontinfo*), for the rasterizer.
  const void* info() const;
  /// Code points the glyph atlas holds; others are drawn as '?'.
  static const std::vector<char32_t>& charset();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace multinav::render
