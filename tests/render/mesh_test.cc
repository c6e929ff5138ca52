// Environment meshes through assimp (in the GL test binary, not under the sanitizers:
// assimp's own allocations would be reported by LeakSanitizer).

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

#include "manikin/render/scene.h"

namespace manikin::render {
namespace {

// Environment meshes through assimp: a unit cube in OBJ (quads, triangulated) and a
// triangle in ASCII STL, scaled from mm; a file that is not a mesh is an error naming it.
TEST(MeshImportTest, ObjAndStl) {
  const std::string dir = ::testing::TempDir();
  {
    std::ofstream obj(dir + "/cube.obj");
    obj << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
           "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
    std::ofstream stl(dir + "/tri.stl");
    stl << "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1000 0 0\nvertex 0 1000 "
           "0\n"
           "endloop\nendfacet\nendsolid t\n";
    std::ofstream bad(dir + "/bad.obj");
    bad << "this is not a mesh\n";
  }
  const Mesh cube = ImportMesh(dir + "/cube.obj");
  EXPECT_EQ(cube.triangles.size(), 12u);
  const Eigen::AlignedBox3f box = WorldBounds(cube, Eigen::Isometry3f::Identity());
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3f(1, 1, 1)));
  const Mesh tri = ImportMesh(dir + "/tri.stl", 0.001f);
  ASSERT_EQ(tri.triangles.size(), 1u);
  EXPECT_TRUE(
      WorldBounds(tri, Eigen::Isometry3f::Identity()).max().isApprox(Eigen::Vector3f(1, 1, 0)));
  KinematicsGeometry kg;
  kg.bodies = {{"/A/A_bod", "A"}, {"/A/B_bod", "A"}};
  SceneGeometry g = BuildSceneGeometry(kg);
  AddMesh(g, "cube", 1, cube, {});
  EXPECT_EQ(g.items.back().body, 1);
  EXPECT_THROW(AddMesh(g, "cube", 5, cube, {}), std::invalid_argument);
  EXPECT_THROW(ImportMesh(dir + "/bad.obj"), std::invalid_argument);
  try {
    ImportMesh(dir + "/none.stl");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("none.stl: no such file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace manikin::render
