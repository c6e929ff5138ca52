// Scene building without GL: tessellation (counts, points on the surface, outward unit
// normals), poses, colours, cameras that frame the bounds, frame selection, bad input.

#include "manikin/render/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "manikin/render/render.h"

namespace manikin::render {
namespace {

KinematicsGeometry OneBody(double degree = 2.0) {
  KinematicsGeometry g;
  g.bodies = {{"/Ped/Head_bod", "Ped"}, {"/Car/Hood_bod", "Car"}, {"/Ped/Neck_bod", "Ped"}};
  g.ellipsoids = {{"/Ped/Head_ell", 0, {}, {0.1, 0.08, 0.12}, degree}};
  g.planes = {{"/Road_pln", -1, {{{0, 0, 0}, {2, 0, 0}, {0, 1, 0}}}}};
  g.cylinders = {{"/Car/Bar_cyl", 1, {}, 0.05, 0.4}};
  return g;
}

KinematicsFrame Rest(size_t bodies, double t = 0.0) {
  KinematicsFrame f;
  f.time = t;
  f.X_WB.resize(bodies);
  return f;
}

// Every vertex lies on |x/a|^n + |y/b|^n + |z/c|^n = 1 and its normal is unit, outward
// (n . p > 0) and along the implicit gradient.
TEST(SceneTest, HyperEllipsoidVerticesLieOnTheSurface) {
  for (double degree : {2.0, 4.0, 8.0}) {
    const SceneGeometry g = BuildSceneGeometry(OneBody(degree), {.segments = 32});
    const Mesh& m = g.meshes[0];
    EXPECT_EQ(m.positions.size(), 17u * 33u);             // (16 + 1) rows of (32 + 1) vertices
    EXPECT_EQ(m.triangles.size(), 2u * 16u * 32u - 64u);  // no degenerate triangles at the poles
    const Eigen::Vector3f axes(0.1f, 0.08f, 0.12f);
    for (size_t i = 0; i < m.positions.size(); ++i) {
      const Eigen::Vector3f& p = m.positions[i];
      float f = 0;
      for (int k = 0; k < 3; ++k)
        f += std::pow(std::abs(p[k] / axes[k]), static_cast<float>(degree));
      EXPECT_NEAR(f, 1.0f, 2e-4f) << "degree " << degree << " vertex " << i;
      EXPECT_NEAR(m.normals[i].norm(), 1.0f, 1e-5f);
      EXPECT_GT(m.normals[i].dot(p), 0.0f);
    }
    // Triangles wind counter-clockwise seen from outside.
    for (const auto& t : m.triangles) {
      const Eigen::Vector3f n =
          (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]);
      const Eigen::Vector3f c = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3;
      EXPECT_GE(n.dot(c), 0.0f);
    }
  }
}

TEST(SceneTest, PlaneCylinderAndCounts) {
  const SceneGeometry g = BuildSceneGeometry(OneBody(), {.segments = 24});
  ASSERT_EQ(g.items.size(), 3u);
  const Mesh& plane = g.meshes[g.items[1].mesh];
  EXPECT_EQ(plane.triangles.size(), 2u);
  EXPECT_TRUE(plane.positions[2].isApprox(Eigen::Vector3f(2, 1, 0)));  // p2 + p3 - p1
  EXPECT_TRUE(plane.normals[0].isApprox(Eigen::Vector3f(0, 0, 1)));
  EXPECT_TRUE(g.items[1].two_sided);
  const Mesh& cyl = g.meshes[g.items[2].mesh];
  EXPECT_EQ(cyl.triangles.size(), 2u * 24u + 2u * 24u);  // the tube and two caps
  for (const Eigen::Vector3f& p : cyl.positions) {
    EXPECT_LE(std::hypot(p.x(), p.y()), 0.05f + 1e-6f);
    EXPECT_NEAR(std::abs(p.z()), 0.2f, 1e-6f);
  }
  EXPECT_EQ(SegmentsFor(480), 32);
  EXPECT_EQ(SegmentsFor(720), 48);
  EXPECT_EQ(SegmentsFor(4320), 96);
}

// A body turned 90 degrees about z and moved: its surface's vertices follow.
TEST(SceneTest, PosesPlaceTheSurfaces) {
  const KinematicsGeometry kg = OneBody();
  KinematicsFrame f = Rest(3, 0.01);
  const double h = std::sqrt(0.5);
  f.X_WB[0] = {{1, 2, 3}, {h, 0, 0, h}};
  const Scene s = BuildScene(kg, f, {.segments = 16});
  EXPECT_EQ(s.time, 0.01);
  ASSERT_EQ(s.placed.size(), 3u);
  // The head's x semi-axis (0.1) now points along y.
  const Eigen::Vector3f tip = s.placed[0].X_WS * Eigen::Vector3f(0.1f, 0, 0);
  EXPECT_TRUE(tip.isApprox(Eigen::Vector3f(1, 2.1f, 3), 1e-6f));
  EXPECT_TRUE(s.bounds.contains(Eigen::Vector3f(1, 2.1f, 3)));
  EXPECT_TRUE(s.bounds.contains(Eigen::Vector3f(2, 1, 0)));  // the road's far corner
  // Wrong number of poses: an error naming the counts.
  try {
    BuildScene(kg, Rest(2), {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2 body poses; the geometry has 3 bodies"),
              std::string::npos)
        << e.what();
  }
}

TEST(SceneTest, ColoursBySystemBodyOrSurface) {
  KinematicsGeometry kg = OneBody();
  kg.ellipsoids.push_back({"/Ped/Neck_ell", 2, {}, {0.05, 0.05, 0.05}, 2});
  const SceneGeometry by_system = BuildSceneGeometry(kg, {.colour_by = ColourBy::kSystem});
  // Head and neck share the Ped system's colour; the car's cylinder differs; the road is grey.
  EXPECT_EQ(by_system.items[0].colour, by_system.items[1].colour);  // ellipsoids first: head, neck
  EXPECT_NE(by_system.items[0].colour, by_system.items[3].colour);
  EXPECT_EQ(by_system.items[2].colour.r, by_system.items[2].colour.g);
  const SceneGeometry by_body = BuildSceneGeometry(kg, {.colour_by = ColourBy::kBody});
  EXPECT_NE(by_body.items[0].colour, by_body.items[1].colour);
  const SceneGeometry by_surface = BuildSceneGeometry(kg, {.colour_by = ColourBy::kSurface});
  EXPECT_NE(by_surface.items[2].colour, by_surface.items[3].colour);
  // By group: the head and the car's bar share a group, the neck is in another, the road
  // in none (grey).
  kg.groups = {{"/Ped/Both_gmb", {"/Ped/Head_ell", "/Car/Bar_cyl"}},
               {"/Ped/Neck_gmb", {"/Ped/Neck_ell", "/Ped/Head_ell"}}};
  const SceneGeometry by_group = BuildSceneGeometry(kg, {.colour_by = ColourBy::kGroup});
  EXPECT_EQ(by_group.items[0].colour, by_group.items[3].colour);
  EXPECT_NE(by_group.items[0].colour, by_group.items[1].colour);
  EXPECT_EQ(by_group.items[2].colour, (Colour{0.70f, 0.70f, 0.70f}));
}

TEST(SceneTest, NodeSurfacesFollowTheirNodes) {
  KinematicsGeometry kg = OneBody();
  kg.node_sets = {{"/Belt/Lap_blt", 2, {}}, {"/Seat_fac", 3, {{0, 1, 2}}}};
  KinematicsFrame f = Rest(3);
  f.p_WN = {{9, 9, 9}, {9, 9, 9}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  const Scene s = BuildScene(kg, f, {});
  ASSERT_EQ(s.node_meshes.size(), 1u);
  // The belt (no triangles) is a line through its two nodes.
  ASSERT_EQ(s.node_lines.size(), 1u);
  EXPECT_EQ(s.node_lines[0].size(), 2u);
  EXPECT_TRUE(s.node_lines[0][0].isApprox(Eigen::Vector3f(9, 9, 9)));
  EXPECT_TRUE(s.node_meshes[0].positions[1].isApprox(Eigen::Vector3f(1, 0, 1)));
  EXPECT_TRUE(s.node_meshes[0].normals[0].isApprox(Eigen::Vector3f(0, 0, 1)));
  f.p_WN.resize(4);
  EXPECT_THROW(BuildScene(kg, f, {}), std::invalid_argument);
}

TEST(SceneTest, BadGeometryNamesTheSurface) {
  KinematicsGeometry kg = OneBody();
  kg.ellipsoids[0].semi_axes[1] = 0;
  try {
    BuildSceneGeometry(kg);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("surface /Ped/Head_ell: semi-axis 0 must be finite and > 0"),
        std::string::npos)
        << e.what();
  }
  kg = OneBody();
  kg.cylinders[0].body = 7;
  EXPECT_THROW(BuildSceneGeometry(kg), std::invalid_argument);
}

// Every corner of the fitted bounds projects inside the image, and the largest projected
// extent nearly fills it (the margin).
TEST(CameraTest, FitCameraFramesTheBounds) {
  const Eigen::AlignedBox3f box(Eigen::Vector3f(-1, -0.3f, 0), Eigen::Vector3f(2, 0.3f, 1.8f));
  for (View v : {View::kFront, View::kSide, View::kTop, View::kIso}) {
    const float aspect = 16.0f / 9.0f;
    const Camera c = FitCamera(v, box, aspect, 0.05f);
    const Eigen::Matrix4f PV = c.ProjectionMatrix(aspect) * c.ViewMatrix();
    float extent = 0;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector4f p =
          PV * box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(k)).homogeneous();
      const Eigen::Vector3f ndc = p.head<3>() / p.w();
      EXPECT_LE(std::abs(ndc.x()), 0.9f + 1e-4f);
      EXPECT_LE(std::abs(ndc.y()), 0.9f + 1e-4f);
      EXPECT_GT(ndc.z(), -1.0f);
      EXPECT_LT(ndc.z(), 1.0f);
      extent = std::max({extent, std::abs(ndc.x()), std::abs(ndc.y())});
    }
    EXPECT_GT(extent, 0.89f);
  }
  // The side view looks along +y with x to the right.
  const Camera side = FitCamera(View::kSide, box, 1.0f);
  const Eigen::Vector4f right =
      side.ViewMatrix() *
      Eigen::Vector4f(box.center().x() + 1, box.center().y(), box.center().z(), 1);
  EXPECT_GT(right.x(), 0.9f);
  EXPECT_EQ(ParseView("iso"), View::kIso);
  EXPECT_THROW(ParseView("back"), std::invalid_argument);
}

TEST(FramesTest, SelectionAndBodies) {
  KinematicsFile f;
  f.geometry = OneBody();
  for (int i = 0; i <= 20; ++i) f.frames.push_back(Rest(3, 0.001 * i));
  EXPECT_EQ(SelectFrames(f, {}, {}, 1, {}).size(), 21u);
  EXPECT_EQ(SelectFrames(f, 0.005, 0.010, 1, {}), (std::vector<size_t>{5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(SelectFrames(f, {}, {}, 5, {}), (std::vector<size_t>{0, 5, 10, 15, 20}));
  EXPECT_EQ(SelectFrames(f, {}, {}, 1, 250.0), (std::vector<size_t>{0, 4, 8, 12, 16, 20}));
  try {
    SelectFrames(f, 0.5, {}, 1, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the run's frames span 0 .. 0.02 s"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(SelectFrames(f, 0.01, 0.005, 1, {}), std::invalid_argument);
  EXPECT_EQ(FindBody(f.geometry, "/Car/Hood_bod"), 1);
  EXPECT_EQ(FindBody(f.geometry, "Neck_bod"), 2);
  try {
    FindBody(f.geometry, "Pelvis_bod");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no body 'Pelvis_bod'"), std::string::npos) << e.what();
  }
}

// Text is burnt in with the 5x7 font: dark pixels inside the text's box, none outside.
TEST(OverlayTest, DrawTextMarksOnlyItsBox) {
  const int w = 80, h = 20;
  std::vector<std::uint8_t> rgb(w * h * 3, 128);
  DrawText(rgb, w, h, 4, 4, "t = 1", 1, {0, 0, 0});
  int dark = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool black = rgb[(y * w + x) * 3] == 0;
      dark += black;
      if (black) {
        EXPECT_GE(x, 4);
        EXPECT_LT(x, 4 + 5 * 6);
        EXPECT_GE(y, 4);
        EXPECT_LT(y, 4 + 7);
      }
    }
  }
  EXPECT_GT(dark, 20);
}

}  // namespace
}  // namespace manikin::render
