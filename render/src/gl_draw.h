#pragma once
// Drawing a posed scene into an off-screen GL context (private to render/; gl_draw.cc is
// the only file with GL calls). One GlDrawer per thread.

#include <cstdint>
#include <memory>
#include <vector>

#include "gl_context.h"
#include "manikin/render/scene.h"

namespace manikin::render {

struct DrawStyle {
  bool wireframe = false;
  bool grid = false;
};

class GlDrawer {
 public:
  // Creates the context and compiles a display list per mesh of `geometry` (kept by
  // reference: it must outlive the drawer). Throws std::runtime_error without a context.
  GlDrawer(const SceneGeometry& geometry, int width, int height);
  ~GlDrawer();
  GlDrawer(const GlDrawer&) = delete;
  GlDrawer& operator=(const GlDrawer&) = delete;

  // Draws `scene` with one camera per view (side by side) and returns the RGBA pixels,
  // top row first (valid until the next Draw).
  const std::uint8_t* Draw(const Scene& scene, const std::vector<Camera>& cameras,
                           const DrawStyle& style);

 private:
  static void DrawMesh(const Mesh& m);

  const SceneGeometry& geometry_;
  int width_, height_;
  std::unique_ptr<GlContext> context_;
  unsigned lists_ = 0;
};

}  // namespace manikin::render
