// PNG files (render.h WritePng, ReadPngRgb): the only file that includes libpng. Frames are
// written with zlib level 1 and the SUB filter: the flat shading and background of a
// rendered frame compress well with it, and at the default level writing would cost as
// much as drawing.

#include <png.h>

#include <cstdio>
#include <stdexcept>

#include "manikin/render/render.h"

namespace manikin::render {

std::string WritePng(const std::string& path, const std::vector<std::uint8_t>& rgb, int width,
                     int height, int level) {
  if (rgb.size() != static_cast<size_t>(width) * height * 3)
    return "WritePng: " + path + ": pixel count does not match the size";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return "cannot create " + path;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    return "cannot write " + path + ": out of memory";
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    return "cannot write " + path;
  }
  png_init_io(png, f);
  png_set_compression_level(png, level);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE,
               PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) {
    png_write_row(png, const_cast<png_bytep>(rgb.data() + static_cast<size_t>(y) * width * 3));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  const bool closed = std::fclose(f) == 0;
  return closed ? "" : "cannot write " + path;
}

std::vector<std::uint8_t> ReadPngRgb(const std::string& path, int* width, int* height) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    throw std::runtime_error(path + ": not a readable PNG (" + image.message + ")");
  }
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr)) {
    throw std::runtime_error(path + ": " + image.message);
  }
  *width = static_cast<int>(image.width);
  *height = static_cast<int>(image.height);
  return rgb;
}

}  // namespace manikin::render
