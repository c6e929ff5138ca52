// Scene building (scene.h): tessellation, posing, palette and cameras; no GL.

#include "manikin/render/scene.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include "manikin/core/output_file.h"

namespace manikin::render {

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

Eigen::Isometry3f ToIsometry(const KinematicsPose& p) {
  Eigen::Isometry3f X = Eigen::Isometry3f::Identity();
  X.linear() = Eigen::Quaternionf(static_cast<float>(p.q[0]), static_cast<float>(p.q[1]),
                                  static_cast<float>(p.q[2]), static_cast<float>(p.q[3]))
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3f(static_cast<float>(p.p[0]), static_cast<float>(p.p[1]),
                                    static_cast<float>(p.p[2]));
  return X;
}

// sign(w) |w|^e: the signed power of the superquadric parametrisation.
float SignedPow(float w, float e) { return std::copysign(std::pow(std::abs(w), e), w); }

void RequirePositive(const std::string& surface, const char* what, double v) {
  if (!(v > 0) || !std::isfinite(v)) {
    throw std::invalid_argument("surface " + surface + ": " + what + " " + FormatRoundTrip(v) +
                                " must be finite and > 0");
  }
}

// Triangles of a (rows + 1) x (columns + 1) vertex grid, counter-clockwise seen from the
// side the grid's (column, row) tangents' cross product points to. Rows whose vertices all
// coincide (poles) get no degenerate triangles.
void GridTriangles(int rows, int columns, bool pole_first, bool pole_last, Mesh& m,
                   std::uint32_t base = 0) {
  auto at = [&](int i, int j) { return base + static_cast<std::uint32_t>(i * (columns + 1) + j); };
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < columns; ++j) {
      if (!(pole_first && i == 0))
        m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      if (!(pole_last && i == rows - 1))
        m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  }
}

}  // namespace

int SegmentsFor(int image_height) {
  return std::clamp(static_cast<int>(std::lround(32.0 * image_height / 480.0)), 32, 96) & ~1;
}

// The hyper-ellipsoid |x/a|^n + |y/b|^n + |z/c|^n = 1, parametrised as
// x = a f(cos v, 2/n) f(cos u, 2/n), y = b f(cos v, 2/n) f(sin u, 2/n), z = c f(sin v, 2/n)
// with f the signed power (Barr 1981), normals from the gradient of the implicit form.
Mesh TessellateEllipsoid(const Eigen::Vector3f& semi_axes, float degree, int segments) {
  Mesh m;
  const int nu = std::max(8, segments), nv = std::max(4, segments / 2);
  const float e = 2.0f / degree;
  for (int i = 0; i <= nv; ++i) {
    const float v = -kPi / 2 + kPi * static_cast<float>(i) / static_cast<float>(nv);
    for (int j = 0; j <= nu; ++j) {
      const float u = -kPi + 2 * kPi * static_cast<float>(j) / static_cast<float>(nu);
      const float cv = i == 0 || i == nv ? 0.0f : std::cos(v), sv = i == 0    ? -1.0f
                                                                    : i == nv ? 1.0f
                                                                              : std::sin(v);
      const Eigen::Vector3f p(semi_axes.x() * SignedPow(cv, e) * SignedPow(std::cos(u), e),
                              semi_axes.y() * SignedPow(cv, e) * SignedPow(std::sin(u), e),
                              semi_axes.z() * SignedPow(sv, e));
      Eigen::Vector3f n;
      for (int k = 0; k < 3; ++k) {
        const float s = p[k] / semi_axes[k];
        n[k] = std::copysign(std::pow(std::abs(s), degree - 1.0f), s) / semi_axes[k];
      }
      if (i == 0 || i == nv) n = Eigen::Vector3f(0, 0, sv);
      m.positions.push_back(p);
      m.normals.push_back(n.normalized());
    }
  }
  GridTriangles(nv, nu, true, true, m);
  return m;
}

// A cylinder of radius r and length l along z, centred on the origin, with flat caps.
Mesh TessellateCylinder(float radius, float length, int segments) {
  Mesh m;
  const int nu = std::max(8, segments);
  for (int i = 0; i <= 1; ++i) {
    for (int j = 0; j <= nu; ++j) {
      const float u = 2 * kPi * static_cast<float>(j) / static_cast<float>(nu);
      m.positions.emplace_back(radius * std::cos(u), radius * std::sin(u),
                               (i == 0 ? -0.5f : 0.5f) * length);
      m.normals.emplace_back(std::cos(u), std::sin(u), 0.0f);
    }
  }
  GridTriangles(1, nu, false, false, m);
  for (int cap = 0; cap <= 1; ++cap) {
    const float z = (cap == 0 ? -0.5f : 0.5f) * length, nz = cap == 0 ? -1.0f : 1.0f;
    const auto centre = static_cast<std::uint32_t>(m.positions.size());
    m.positions.emplace_back(0.0f, 0.0f, z);
    m.normals.emplace_back(0.0f, 0.0f, nz);
    for (int j = 0; j <= nu; ++j) {
      const float u = 2 * kPi * static_cast<float>(j) / static_cast<float>(nu);
      m.positions.emplace_back(radius * std::cos(u), radius * std::sin(u), z);
      m.normals.emplace_back(0.0f, 0.0f, nz);
    }
    for (int j = 0; j < nu; ++j) {
      const std::uint32_t a = centre + 1 + static_cast<std::uint32_t>(j), b = a + 1;
      m.triangles.push_back(cap == 0 ? std::array<std::uint32_t, 3>{centre, b, a}
                                     : std::array<std::uint32_t, 3>{centre, a, b});
    }
  }
  return m;
}

// The parallelogram p1 + s (p2 - p1) + t (p3 - p1), s, t in [0, 1].
Mesh TessellatePlane(const std::array<std::array<double, 3>, 3>& points) {
  Mesh m;
  Eigen::Vector3f p[3];
  for (int k = 0; k < 3; ++k)
    p[k] = Eigen::Vector3d(points[k][0], points[k][1], points[k][2]).cast<float>();
  const Eigen::Vector3f n = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
  m.positions = {p[0], p[1], p[1] + p[2] - p[0], p[2]};
  m.normals.assign(4, n);
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

Colour PaletteColour(int index) {
  static const Colour kPalette[] = {
      {0.86f, 0.60f, 0.45f}, {0.38f, 0.56f, 0.80f}, {0.56f, 0.74f, 0.45f}, {0.82f, 0.70f, 0.36f},
      {0.64f, 0.50f, 0.76f}, {0.42f, 0.72f, 0.74f}, {0.82f, 0.46f, 0.54f}, {0.70f, 0.62f, 0.48f},
      {0.44f, 0.48f, 0.66f}, {0.62f, 0.62f, 0.62f}};
  constexpr int kN = sizeof(kPalette) / sizeof(kPalette[0]);
  return kPalette[((index % kN) + kN) % kN];
}

SceneGeometry BuildSceneGeometry(const KinematicsGeometry& g, const SceneOptions& o) {
  SceneGeometry sg;
  std::map<std::string, int> system_index;
  std::vector<int> body_system;
  for (const KinematicsBody& b : g.bodies) {
    sg.body_names.push_back(b.name);
    body_system.push_back(
        system_index.emplace(b.system, static_cast<int>(system_index.size())).first->second);
  }
  const Colour kReference{0.86f, 0.86f, 0.84f};  // the environment (reference space)
  std::map<std::string, int> group_of;           // surface name -> its first group
  for (size_t k = 0; k < g.groups.size(); ++k) {
    for (const std::string& s : g.groups[k].surfaces) group_of.emplace(s, static_cast<int>(k));
  }
  auto colour = [&](const std::string& surface, int body, int item) {
    if (o.colour_by == ColourBy::kSurface) return PaletteColour(item);
    if (o.colour_by == ColourBy::kGroup) {
      const auto it = group_of.find(surface);
      return it == group_of.end() ? Colour{0.70f, 0.70f, 0.70f} : PaletteColour(it->second);
    }
    if (body < 0) return kReference;
    return PaletteColour(o.colour_by == ColourBy::kBody ? body : body_system[body]);
  };
  auto check_body = [&](const std::string& name, int body) {
    if (body < -1 || body >= static_cast<int>(g.bodies.size())) {
      throw std::invalid_argument("surface " + name + ": body index " + std::to_string(body) +
                                  " out of range");
    }
  };
  auto add = [&](const std::string& name, int body, Mesh mesh, const Eigen::Isometry3f& X_BS,
                 bool two_sided) {
    check_body(name, body);
    SceneItem item{name,
                   body,
                   static_cast<int>(sg.meshes.size()),
                   X_BS,
                   colour(name, body, static_cast<int>(sg.items.size())),
                   two_sided};
    sg.meshes.push_back(std::move(mesh));
    sg.items.push_back(std::move(item));
  };
  for (const KinematicsEllipsoid& e : g.ellipsoids) {
    for (int k = 0; k < 3; ++k) RequirePositive(e.name, "semi-axis", e.semi_axes[k]);
    if (!(e.degree >= 2) || !std::isfinite(e.degree)) {
      throw std::invalid_argument("surface " + e.name + ": degree " + FormatRoundTrip(e.degree) +
                                  " must be >= 2");
    }
    const Eigen::Vector3f axes(static_cast<float>(e.semi_axes[0]),
                               static_cast<float>(e.semi_axes[1]),
                               static_cast<float>(e.semi_axes[2]));
    add(e.name, e.body, TessellateEllipsoid(axes, static_cast<float>(e.degree), o.segments),
        ToIsometry(e.X_BS), false);
  }
  for (const KinematicsPlane& p : g.planes) {
    const Eigen::Vector3d a(p.points[0][0], p.points[0][1], p.points[0][2]),
        b(p.points[1][0], p.points[1][1], p.points[1][2]),
        c(p.points[2][0], p.points[2][1], p.points[2][2]);
    RequirePositive(p.name, "area", (b - a).cross(c - a).norm());
    add(p.name, p.body, TessellatePlane(p.points), Eigen::Isometry3f::Identity(), true);
  }
  for (const KinematicsCylinder& c : g.cylinders) {
    RequirePositive(c.name, "radius", c.radius);
    RequirePositive(c.name, "length", c.length);
    add(c.name, c.body,
        TessellateCylinder(static_cast<float>(c.radius), static_cast<float>(c.length), o.segments),
        ToIsometry(c.X_BS), false);
  }
  int first = 0;
  for (size_t k = 0; k < g.node_sets.size(); ++k) {
    const KinematicsNodeSet& ns = g.node_sets[k];
    if (!ns.triangles.empty()) {
      SceneGeometry::NodeSurface s{
          ns.name, first, {}, PaletteColour(static_cast<int>(system_index.size() + k))};
      for (const auto& t : ns.triangles) {
        s.triangles.push_back({static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[1]),
                               static_cast<std::uint32_t>(t[2])});
      }
      sg.node_surfaces.push_back(std::move(s));
    } else if (ns.node_count >= 2) {
      sg.node_lines.push_back({ns.name, first, ns.node_count, Colour{0.25f, 0.25f, 0.30f}});
    }
    first += ns.node_count;
  }
  return sg;
}

Eigen::AlignedBox3f WorldBounds(const Mesh& mesh, const Eigen::Isometry3f& X_WS) {
  Eigen::AlignedBox3f box;
  for (const Eigen::Vector3f& p : mesh.positions) box.extend(X_WS * p);
  return box;
}

Scene PoseScene(const SceneGeometry& g, const KinematicsFrame& frame) {
  if (frame.X_WB.size() != g.body_names.size()) {
    throw std::invalid_argument("frame at t = " + FormatRoundTrip(frame.time) + " s has " +
                                std::to_string(frame.X_WB.size()) +
                                " body poses; the geometry has " +
                                std::to_string(g.body_names.size()) + " bodies");
  }
  Scene s;
  s.time = frame.time;
  std::vector<Eigen::Isometry3f> X_WB;
  X_WB.reserve(frame.X_WB.size());
  for (const KinematicsPose& p : frame.X_WB) X_WB.push_back(ToIsometry(p));
  for (size_t i = 0; i < g.items.size(); ++i) {
    const SceneItem& it = g.items[i];
    const Eigen::Isometry3f X_WS = it.body < 0 ? it.X_BS : X_WB[it.body] * it.X_BS;
    s.placed.push_back({static_cast<int>(i), X_WS, WorldBounds(g.meshes[it.mesh], X_WS)});
    s.bounds.extend(s.placed.back().bounds);
    if (it.body >= 0) s.moving_bounds.extend(s.placed.back().bounds);
  }
  for (const SceneGeometry::NodeSurface& ns : g.node_surfaces) {
    Mesh m;
    m.triangles = ns.triangles;
    std::uint32_t last = 0;
    for (const auto& t : ns.triangles) last = std::max({last, t[0], t[1], t[2]});
    if (ns.first_node + static_cast<size_t>(last) >= frame.p_WN.size()) {
      throw std::invalid_argument("frame at t = " + FormatRoundTrip(frame.time) + " s has " +
                                  std::to_string(frame.p_WN.size()) + " node positions; surface " +
                                  ns.name + " needs " + std::to_string(ns.first_node + last + 1));
    }
    for (std::uint32_t k = 0; k <= last; ++k) {
      const auto& p = frame.p_WN[ns.first_node + k];
      m.positions.emplace_back(static_cast<float>(p[0]), static_cast<float>(p[1]),
                               static_cast<float>(p[2]));
    }
    // Smooth normals: the area-weighted sum of the faces around each node.
    m.normals.assign(m.positions.size(), Eigen::Vector3f::Zero());
    for (const auto& t : m.triangles) {
      const Eigen::Vector3f n =
          (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]);
      for (std::uint32_t v : t) m.normals[v] += n;
    }
    for (Eigen::Vector3f& n : m.normals)
      n = n.norm() > 0 ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f(0, 0, 1);
    s.bounds.extend(WorldBounds(m, Eigen::Isometry3f::Identity()));
    s.node_meshes.push_back(std::move(m));
  }
  for (const SceneGeometry::NodeLine& nl : g.node_lines) {
    if (static_cast<size_t>(nl.first_node + nl.node_count) > frame.p_WN.size()) {
      throw std::invalid_argument("frame at t = " + FormatRoundTrip(frame.time) + " s has " +
                                  std::to_string(frame.p_WN.size()) + " node positions; " +
                                  nl.name + " needs " +
                                  std::to_string(nl.first_node + nl.node_count));
    }
    std::vector<Eigen::Vector3f> line;
    for (int k = 0; k < nl.node_count; ++k) {
      const auto& p = frame.p_WN[nl.first_node + k];
      line.emplace_back(static_cast<float>(p[0]), static_cast<float>(p[1]),
                        static_cast<float>(p[2]));
      s.bounds.extend(line.back());
    }
    s.node_lines.push_back(std::move(line));
  }
  return s;
}

Scene BuildScene(const KinematicsGeometry& geometry, const KinematicsFrame& frame,
                 const SceneOptions& options) {
  return PoseScene(BuildSceneGeometry(geometry, options), frame);
}

// ---------------------------------------------------------------------------- Cameras

Eigen::Matrix4f Camera::ViewMatrix() const {
  const Eigen::Vector3f f = (target - eye).normalized();
  const Eigen::Vector3f s = f.cross(up).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f V = Eigen::Matrix4f::Identity();
  V.block<1, 3>(0, 0) = s.transpose();
  V.block<1, 3>(1, 0) = u.transpose();
  V.block<1, 3>(2, 0) = -f.transpose();
  V(0, 3) = -s.dot(eye);
  V(1, 3) = -u.dot(eye);
  V(2, 3) = f.dot(eye);
  return V;
}

Eigen::Matrix4f Camera::ProjectionMatrix(float aspect) const {
  const float t = 1.0f / std::tan(0.5f * fov_y_degrees * kPi / 180.0f);
  Eigen::Matrix4f P = Eigen::Matrix4f::Zero();
  P(0, 0) = t / aspect;
  P(1, 1) = t;
  P(2, 2) = (far_plane + near_plane) / (near_plane - far_plane);
  P(2, 3) = 2 * far_plane * near_plane / (near_plane - far_plane);
  P(3, 2) = -1;
  return P;
}

void ViewDirection(View view, Eigen::Vector3f* from, Eigen::Vector3f* up) {
  *up = Eigen::Vector3f::UnitZ();
  switch (view) {
    case View::kSide:
      *from = -Eigen::Vector3f::UnitY();
      break;
    case View::kFront:
      *from = Eigen::Vector3f::UnitX();
      break;
    case View::kTop:
      *from = Eigen::Vector3f::UnitZ();
      *up = Eigen::Vector3f::UnitX();
      break;
    case View::kIso:
      *from = Eigen::Vector3f(1, -1, 1).normalized();
      break;
  }
}

Camera FitCamera(View view, const Eigen::AlignedBox3f& bounds, float aspect, float margin) {
  Camera c;
  Eigen::Vector3f from, up;
  ViewDirection(view, &from, &up);
  const Eigen::AlignedBox3f box =
      bounds.isEmpty() ? Eigen::AlignedBox3f(Eigen::Vector3f(-1, -1, -1), Eigen::Vector3f(1, 1, 1))
                       : bounds;
  const Eigen::Vector3f centre = box.center();
  const Eigen::Vector3f right = (-from).cross(up).normalized(), cam_up = right.cross(-from);
  const float ty = std::tan(0.5f * c.fov_y_degrees * kPi / 180.0f) * (1.0f - 2.0f * margin);
  const float tx = ty * aspect;
  float distance = 0.0f, radius = 0.0f;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3f w = box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(k)) - centre;
    radius = std::max(radius, w.norm());
    // The eye at centre + distance * from sees w at depth distance - w.from.
    distance = std::max({distance, w.dot(from) + std::abs(w.dot(right)) / tx,
                         w.dot(from) + std::abs(w.dot(cam_up)) / ty});
  }
  distance = std::max(distance, 1e-3f + radius);
  c.target = centre;
  c.eye = centre + distance * from;
  c.up = up;
  c.near_plane = std::max(1e-3f, 0.5f * (distance - radius));
  c.far_plane = distance + 4.0f * radius + 1.0f;
  return c;
}

View ParseView(const std::string& name) {
  if (name == "front") return View::kFront;
  if (name == "side") return View::kSide;
  if (name == "top") return View::kTop;
  if (name == "iso") return View::kIso;
  throw std::invalid_argument("view '" + name + "' is not front, side, top or iso");
}

}  // namespace manikin::render
