// The OSMesa backend of GlContext (gl_context.h): the only file that includes OSMesa.

#include <GL/osmesa.h>

#include <vector>

#include "gl_context.h"

namespace manikin::render {

namespace {

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext(OSMesaContext ctx, int w, int h)
      : ctx_(ctx), w_(w), h_(h), pixels_(static_cast<size_t>(w) * h * 4) {}
  ~OsMesaContext() override { OSMesaDestroyContext(ctx_); }

  bool MakeCurrent() override {
    if (!OSMesaMakeCurrent(ctx_, pixels_.data(), GL_UNSIGNED_BYTE, w_, h_)) return false;
    OSMesaPixelStore(OSMESA_Y_UP, 0);  // first row at the top, as PNG wants it
    return true;
  }
  const std::uint8_t* Pixels() const override { return pixels_.data(); }
  int width() const override { return w_; }
  int height() const override { return h_; }

 private:
  OSMesaContext ctx_;
  int w_, h_;
  std::vector<std::uint8_t> pixels_;
};

}  // namespace

std::unique_ptr<GlContext> CreateOsMesaContext(int width, int height, std::string* error) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_COMPAT_PROFILE,
                         0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx) {
    if (error) *error = "cannot create an OSMesa context (is libosmesa6 installed?)";
    return nullptr;
  }
  auto c = std::make_unique<OsMesaContext>(ctx, width, height);
  if (!c->MakeCurrent()) {
    if (error)
      *error = "cannot make an OSMesa context of " + std::to_string(width) + "x" +
               std::to_string(height) + " current";
    return nullptr;
  }
  return c;
}

}  // namespace manikin::render
