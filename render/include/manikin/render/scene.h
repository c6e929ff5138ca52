#pragma once
// What a frame shows, as plain data (no GL): the surfaces of a kinematics file tessellated
// once into meshes, posed for a frame, coloured, with cameras that frame them
// (docs/tools/manikin-render.md). Everything here is testable without a GL context; the
// drawing is render/src/gl_draw.cc.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "manikin/core/kinematics_file.h"

namespace manikin::render {

struct Colour {
  float r = 0.7f, g = 0.7f, b = 0.7f;  // [0, 1]
  bool operator==(const Colour&) const = default;
};

// A triangle mesh in its own frame: one normal per vertex (smooth shading).
struct Mesh {
  std::vector<Eigen::Vector3f> positions;  // [m]
  std::vector<Eigen::Vector3f> normals;    // unit
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// Colour by system, by body, by surface, or by surface group (the deck's GROUP_MB, the
// contact groups: a surface takes its first group's colour, surfaces in no group grey).
enum class ColourBy { kSystem, kBody, kSurface, kGroup };

struct SceneOptions {
  // Segments around an ellipsoid's (or cylinder's) axis; half as many from pole to pole.
  // manikin-render picks it from the image height (SegmentsFor).
  int segments = 48;
  ColourBy colour_by = ColourBy::kSystem;
};

// The segments that make a surface look smooth at an image height [px]: 32 at 480 px
// rising to 96 at 2160 px.
int SegmentsFor(int image_height);

// One surface to draw: which mesh, fixed to which body (-1: the reference space), its pose
// on that body, its colour.
struct SceneItem {
  std::string name;  // the surface's full name, e.g. "/Ped/Head_ell"
  int body = -1;     // index into KinematicsGeometry::bodies
  int mesh = -1;     // index into SceneGeometry::meshes
  Eigen::Isometry3f X_BS = Eigen::Isometry3f::Identity();  // surface frame in the body frame
  Colour colour;
  bool two_sided = false;  // planes: lit from both sides
};

// The tessellated geometry of a kinematics file, built once per render.
struct SceneGeometry {
  std::vector<Mesh> meshes;
  std::vector<SceneItem> items;
  std::vector<std::string> body_names;  // as in the kinematics file
  // Deforming surfaces (node sets with triangles): drawn from each frame's node positions.
  struct NodeSurface {
    std::string name;
    int first_node = 0;  // index of its first node in KinematicsFrame::p_WN
    std::vector<std::array<std::uint32_t, 3>> triangles;
    Colour colour;
  };
  std::vector<NodeSurface> node_surfaces;
  // Node sets without triangles (belts): drawn as a thick line through their nodes.
  struct NodeLine {
    std::string name;
    int first_node = 0;
    int node_count = 0;
    Colour colour;
  };
  std::vector<NodeLine> node_lines;
};

// Tessellates every ellipsoid (any DEGREE), plane and cylinder of `geometry`, and takes the
// triangles of its node sets. Throws std::invalid_argument naming the surface when its
// dimensions are not positive and finite.
SceneGeometry BuildSceneGeometry(const KinematicsGeometry& geometry,
                                 const SceneOptions& options = {});

// A triangle mesh from a file assimp reads (OBJ, STL, glTF, PLY, ...), its coordinates
// multiplied by `scale` (0.001 for a file in mm), with smooth normals where the file has
// none. Throws std::invalid_argument naming the file when it cannot be read or has no
// triangles.
Mesh ImportMesh(const std::string& path, float scale = 1.0f);

// Adds `mesh` (in the body frame, or in the reference space for body -1) to the geometry,
// lit on both sides (imported meshes are often not closed or consistently wound).
void AddMesh(SceneGeometry& geometry, const std::string& name, int body, Mesh mesh, Colour colour);

// A mesh placed in the world for one frame.
struct PlacedItem {
  int item = -1;                                           // index into SceneGeometry::items
  Eigen::Isometry3f X_WS = Eigen::Isometry3f::Identity();  // surface frame in the world
  Eigen::AlignedBox3f bounds;                              // of its mesh in the world
};

// One frame: every item placed, the deforming surfaces' world meshes, the world bounds.
struct Scene {
  double time = 0.0;  // [s]
  std::vector<PlacedItem> placed;
  std::vector<Mesh> node_meshes;  // one per SceneGeometry::node_surfaces, in world coordinates
  std::vector<std::vector<Eigen::Vector3f>> node_lines;  // one per SceneGeometry::node_lines
  Eigen::AlignedBox3f bounds;                            // of everything drawn
  Eigen::AlignedBox3f moving_bounds;  // of the surfaces on bodies (what cameras frame)
};

// Poses `geometry` for `frame`. Throws std::invalid_argument when the frame's body or node
// count does not match the geometry.
Scene PoseScene(const SceneGeometry& geometry, const KinematicsFrame& frame);

// Both steps at once (tests, single frames).
Scene BuildScene(const KinematicsGeometry& geometry, const KinematicsFrame& frame,
                 const SceneOptions& options = {});

// A mesh's vertices in world coordinates.
Eigen::AlignedBox3f WorldBounds(const Mesh& mesh, const Eigen::Isometry3f& X_WS);

// The default palette: muted, distinguishable colours, cycled by index.
Colour PaletteColour(int index);

// ---------------------------------------------------------------------------- Cameras

enum class View { kFront, kSide, kTop, kIso };

// A perspective camera: eye, target, up, vertical field of view.
struct Camera {
  Eigen::Vector3f eye{0, -5, 1};
  Eigen::Vector3f target{0, 0, 1};
  Eigen::Vector3f up{0, 0, 1};
  float fov_y_degrees = 30.0f;
  float near_plane = 0.05f, far_plane = 100.0f;  // [m]

  Eigen::Matrix4f ViewMatrix() const;                    // world -> camera (OpenGL convention)
  Eigen::Matrix4f ProjectionMatrix(float aspect) const;  // camera -> clip
};

// The direction a view looks from (unit, from the target towards the eye) and its up axis,
// in the crash convention x forward, y left, z up: side looks from -y (x to the right),
// front from +x, top from +z (x up the image), iso from (1, -1, 1).
void ViewDirection(View view, Eigen::Vector3f* from, Eigen::Vector3f* up);

// A camera looking from `view` that fits `bounds` into an image of `aspect` (width /
// height) with a margin of `margin` (fraction of the image) on every side.
Camera FitCamera(View view, const Eigen::AlignedBox3f& bounds, float aspect, float margin = 0.06f);

// Parses "front", "side", "top", "iso"; throws std::invalid_argument naming the choices.
View ParseView(const std::string& name);

}  // namespace manikin::render
