#include "render/font.hpp"

#include <stb/stb_truetype.h>

#include <algorithm>
#include <array>
#include <filesystem>

#include "scenes/foundation/file_io.hpp"

namespace multinav::render {

std::vector<char32_t> decode_utf8(std::string_view text) {
  std::vector<char32_t> out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    int extra = 0;
    char32_t cp = 0;
    if (c < 0x80) {
      cp = c;
    } else if ((c & 0xE0) == 0xC0) {
      cp = c & 0x1F, extra = 1;
    } else if ((c & 0xF0) == 0xE0) {
      cp = c & 0x0F, extra = 2;
    } else if ((c & 0xF8) == 0xF0) {
      cp = c & 0x07, extra = 3;
    } else {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    if (i + static_cast<std::size_t>(extra) >= text.size()) {  // truncated sequence
      out.push_back(0xFFFD);
      break;
    }
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      const auto cc = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
      if ((cc & 0xC0) != 0x80) {
        ok = false;
        break;
      }
      cp = (cp << 6) | (cc & 0x3F);
    }
    if (!ok) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    out.push_back(cp);
    i += static_cast<std::size_t>(extra) + 1;
  }
  return out;
}

struct Font::Impl {
  std::string path;
  std::vector<unsigned char> bytes;
  stbtt_fontinfo info{};
  float units_per_em_scale = 0.0f;  // stbtt_ScaleForMappingEmToPixels(1)
  float cap_height_units = 0.0f;
};

namespace {

// Debian/Ubuntu (fonts-dejavu-core), Fedora, Arch, Homebrew-style prefixes.
constexpr std::array<const char*, 4> kDefaultFonts = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf", "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf"};

std::string default_font() {
  for (const char* p : kDefaultFonts) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(p, ec)) return p;
  }
  throw FileError(std::string("cannot find the DejaVu Sans font (looked for ") + kDefaultFonts[0] +
                  " and other usual places): install it with `apt-get install fonts-dejavu-core`");
}

}  // namespace

Font::Font(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path.empty() ? default_font() : path;
  std::string data;
  try {
    data = read_text_file(impl_->path, 64u << 20);
  } catch (const FileError& e) {
    throw FileError(std::string(e.what()) +
                    " (the font; install DejaVu Sans with `apt-get install fonts-dejavu-core`)");
  }
  impl_->bytes.assign(data.begin(), data.end());
  const int offset = stbtt_GetFontOffsetForIndex(impl_->bytes.data(), 0);
  if (offset < 0 || !stbtt_InitFont(&impl_->info, impl_->bytes.data(), offset)) {
    throw FileError(impl_->path + ": not a TrueType font");
  }
  impl_->units_per_em_scale = stbtt_ScaleForMappingEmToPixels(&impl_->info, 1.0f);
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  if (stbtt_GetCodepointBox(&impl_->info, 'H', &x0, &y0, &x1, &y1)) {
    impl_->cap_height_units = static_cast<float>(y1);
  } else {
    int ascent = 0, descent = 0, gap = 0;
    stbtt_GetFontVMetrics(&impl_->info, &ascent, &descent, &gap);
    impl_->cap_height_units = 0.7f * static_cast<float>(ascent);
  }
}

Font::~Font() = default;

float Font::text_width(std::string_view utf8, float size_px) const {
  const float scale = impl_->units_per_em_scale * size_px;
  const auto& set = charset();
  float width = 0.0f;
  char32_t prev = 0;
  for (char32_t cp : decode_utf8(utf8)) {
    if (!std::binary_search(set.begin(), set.end(), cp)) cp = '?';
    int advance = 0, lsb = 0;
    stbtt_GetCodepointHMetrics(&impl_->info, static_cast<int>(cp), &advance, &lsb);
    if (prev != 0) {
      width += scale * static_cast<float>(stbtt_GetCodepointKernAdvance(
                           &impl_->info, static_cast<int>(prev), static_cast<int>(cp)));
    }
    width += scale * static_cast<float>(advance);
    prev = cp;
  }
  return width;
}

float Font::cap_height(float size_px) const {
  return impl_->cap_height_units * impl_->units_per_em_scale * size_px;
}

const std::vector<unsigned char>& Font::bytes() const {
  return impl_->bytes;
}
const std::string& Font::path() const {
  return impl_->path;
}
const void* Font::info() const {
  return &impl_->info;
}

const std::vector<char32_t>& Font::charset() {
  // Printable ASCII plus the few symbols the plots use (degree, times, Delta, dashes, ellipsis,
  // minus, middle dot, plus-minus); sorted for binary search.
  static const std::vector<char32_t> set = [] {
    std::vector<char32_t> s;
    for (char32_t c = 32; c < 127; ++c) s.push_back(c);
    for (char32_t c : {0xB0, 0xB1, 0xB7, 0xD7, 0x394, 0x2013, 0x2014, 0x2026, 0x2212}) {
      s.push_back(c);
    }
    std::sort(s.begin(), s.end());
    return s;
  }();
  return set;
}

}  // namespace multinav::render
