// GL drawing of a posed scene (gl_draw.h): the only file with GL calls. Fixed-function
// OpenGL 1.5 (what every OSMesa build has): one display list per mesh, two lights, colour
// material, optional wireframe overlay and ground grid.

#include "gl_draw.h"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace manikin::render {

GlDrawer::GlDrawer(const SceneGeometry& geometry, int width, int height)
    : geometry_(geometry), width_(width), height_(height) {
  std::string error;
  context_ = CreateOsMesaContext(width, height, &error);
  if (!context_) throw std::runtime_error(error);
  lists_ = static_cast<unsigned>(
      glGenLists(static_cast<GLsizei>(std::max<size_t>(1, geometry.meshes.size()))));
  for (size_t k = 0; k < geometry.meshes.size(); ++k) {
    const Mesh& m = geometry.meshes[k];
    glNewList(lists_ + static_cast<GLuint>(k), GL_COMPILE);
    DrawMesh(m);
    glEndList();
  }
}

GlDrawer::~GlDrawer() {
  if (context_ && context_->MakeCurrent())
    glDeleteLists(lists_, static_cast<GLsizei>(std::max<size_t>(1, geometry_.meshes.size())));
}

void GlDrawer::DrawMesh(const Mesh& m) {
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glVertexPointer(3, GL_FLOAT, sizeof(Eigen::Vector3f), m.positions.data());
  glNormalPointer(GL_FLOAT, sizeof(Eigen::Vector3f), m.normals.data());
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(3 * m.triangles.size()), GL_UNSIGNED_INT,
                 m.triangles.data());
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
}

namespace {

void Lights() {
  // In eye coordinates: a key light from the upper left behind the viewer, a weaker fill
  // from the lower right.
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  const GLfloat key[4] = {-0.35f, 0.55f, 1.0f, 0.0f}, fill[4] = {0.5f, -0.4f, 0.6f, 0.0f};
  const GLfloat key_d[4] = {0.78f, 0.78f, 0.76f, 1}, fill_d[4] = {0.30f, 0.30f, 0.32f, 1};
  const GLfloat ambient[4] = {0.22f, 0.22f, 0.24f, 1}, spec[4] = {0.18f, 0.18f, 0.18f, 1},
                none[4] = {0, 0, 0, 1};
  glLightfv(GL_LIGHT0, GL_POSITION, key);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, key_d);
  glLightfv(GL_LIGHT0, GL_SPECULAR, spec);
  glLightfv(GL_LIGHT1, GL_POSITION, fill);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_d);
  glLightfv(GL_LIGHT1, GL_SPECULAR, none);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glEnable(GL_LIGHT0);
  glEnable(GL_LIGHT1);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, spec);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 24.0f);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnable(GL_COLOR_MATERIAL);
}

// Grid lines on z = 0 under the bounds, at a round spacing (0.1, 0.2, 0.5, 1, ... m),
// lifted 1 mm so that a road or floor plane at z = 0 does not hide them.
void Grid(const Eigen::AlignedBox3f& bounds) {
  if (bounds.isEmpty()) return;
  const float extent = std::max(bounds.sizes().x(), bounds.sizes().y());
  float step = std::pow(10.0f, std::floor(std::log10(std::max(extent, 0.1f) / 8.0f)));
  if (extent / step > 40)
    step *= 5;
  else if (extent / step > 20)
    step *= 2;
  const float x0 = std::floor((bounds.min().x() - 0.25f * extent) / step) * step;
  const float x1 = std::ceil((bounds.max().x() + 0.25f * extent) / step) * step;
  const float y0 = std::floor((bounds.min().y() - 0.25f * extent) / step) * step;
  const float y1 = std::ceil((bounds.max().y() + 0.25f * extent) / step) * step;
  glDisable(GL_LIGHTING);
  glColor3f(0.72f, 0.73f, 0.75f);
  glBegin(GL_LINES);
  const float z = 1e-3f;
  for (float x = x0; x <= x1 + 0.5f * step; x += step) glVertex3f(x, y0, z), glVertex3f(x, y1, z);
  for (float y = y0; y <= y1 + 0.5f * step; y += step) glVertex3f(x0, y, z), glVertex3f(x1, y, z);
  glEnd();
}

}  // namespace

const std::uint8_t* GlDrawer::Draw(const Scene& scene, const std::vector<Camera>& cameras,
                                   const DrawStyle& style) {
  if (!context_->MakeCurrent()) throw std::runtime_error("cannot make the GL context current");
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, width_, height_);
  glClearColor(0.96f, 0.96f, 0.97f, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  const int n = static_cast<int>(cameras.size());
  for (int v = 0; v < n; ++v) {
    const int x0 = v * width_ / n, x1 = (v + 1) * width_ / n;
    glViewport(x0, 0, x1 - x0, height_);
    glScissor(x0, 0, x1 - x0, height_);
    glEnable(GL_SCISSOR_TEST);
    glClear(GL_DEPTH_BUFFER_BIT);
    const float aspect = static_cast<float>(x1 - x0) / static_cast<float>(height_);
    glMatrixMode(GL_PROJECTION);
    const Eigen::Matrix4f P = cameras[v].ProjectionMatrix(aspect);
    glLoadMatrixf(P.data());
    glEnable(GL_LIGHTING);
    Lights();
    const Eigen::Matrix4f V = cameras[v].ViewMatrix();
    glLoadMatrixf(V.data());
    if (style.grid) Grid(scene.bounds);
    glEnable(GL_LIGHTING);
    for (int pass = 0; pass < (style.wireframe ? 2 : 1); ++pass) {
      if (pass == 0) {
        glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        if (style.wireframe) {
          glEnable(GL_POLYGON_OFFSET_FILL);
          glPolygonOffset(1.0f, 1.0f);
        }
      } else {
        glDisable(GL_POLYGON_OFFSET_FILL);
        glDisable(GL_LIGHTING);
        glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
      }
      for (const PlacedItem& p : scene.placed) {
        const SceneItem& it = geometry_.items[p.item];
        const bool two = it.two_sided;
        if (two) {
          glDisable(GL_CULL_FACE);
          glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
        }
        if (pass == 0)
          glColor3f(it.colour.r, it.colour.g, it.colour.b);
        else
          glColor3f(0.5f * it.colour.r, 0.5f * it.colour.g, 0.5f * it.colour.b);
        glPushMatrix();
        glMultMatrixf(p.X_WS.matrix().data());
        glCallList(lists_ + static_cast<GLuint>(it.mesh));
        glPopMatrix();
        if (two) {
          glEnable(GL_CULL_FACE);
          glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
        }
      }
      glDisable(GL_CULL_FACE);
      glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
      for (size_t k = 0; k < scene.node_meshes.size(); ++k) {
        const Colour& c = geometry_.node_surfaces[k].colour;
        glColor3f(pass == 0 ? c.r : 0.5f * c.r, pass == 0 ? c.g : 0.5f * c.g,
                  pass == 0 ? c.b : 0.5f * c.b);
        DrawMesh(scene.node_meshes[k]);
      }
      glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
      glEnable(GL_CULL_FACE);
    }
    // Belts: thick unlit lines through their nodes.
    glDisable(GL_LIGHTING);
    glLineWidth(std::max(2.0f, static_cast<float>(height_) / 240.0f));
    for (size_t k = 0; k < scene.node_lines.size(); ++k) {
      const Colour& c = geometry_.node_lines[k].colour;
      glColor3f(c.r, c.g, c.b);
      glBegin(GL_LINE_STRIP);
      for (const Eigen::Vector3f& p : scene.node_lines[k]) glVertex3f(p.x(), p.y(), p.z());
      glEnd();
    }
    glLineWidth(1.0f);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  }
  glFinish();
  return context_->Pixels();
}

}  // namespace manikin::render
