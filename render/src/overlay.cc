// Text burnt into frames (render.h DrawText) with the 5x7 font of font5x7.h.

#include <algorithm>

#include "font5x7.h"
#include "manikin/render/render.h"

namespace manikin::render {

void DrawText(std::vector<std::uint8_t>& rgb, int width, int height, int x, int y,
              const std::string& text, int scale, std::array<std::uint8_t, 3> colour) {
  scale = std::max(1, scale);
  const int advance = (kGlyphWidth + 1) * scale, pad = 2 * scale;
  auto put = [&](int px, int py, std::array<std::uint8_t, 3> c, float alpha) {
    if (px < 0 || py < 0 || px >= width || py >= height) return;
    std::uint8_t* p = rgb.data() + (static_cast<size_t>(py) * width + px) * 3;
    for (int k = 0; k < 3; ++k)
      p[k] = static_cast<std::uint8_t>(alpha * c[k] + (1 - alpha) * p[k] + 0.5f);
  };
  // A light box under the text, blended, so that it reads on any background.
  const int w = static_cast<int>(text.size()) * advance - scale + 2 * pad,
            h = kGlyphHeight * scale + 2 * pad;
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) put(x - pad + i, y - pad + j, {255, 255, 255}, 0.7f);
  }
  for (size_t n = 0; n < text.size(); ++n) {
    const unsigned char ch = static_cast<unsigned char>(text[n]);
    const std::uint8_t* glyph = kFont5x7[(ch >= 32 && ch <= 126 ? ch : '?') - 32];
    for (int row = 0; row < kGlyphHeight; ++row) {
      for (int col = 0; col < kGlyphWidth; ++col) {
        if (!(glyph[row] & (0x10 >> col))) continue;
        for (int sy = 0; sy < scale; ++sy) {
          for (int sx = 0; sx < scale; ++sx) {
            put(x + static_cast<int>(n) * advance + col * scale + sx, y + row * scale + sy, colour,
                1.0f);
          }
        }
      }
    }
  }
}

}  // namespace manikin::render
