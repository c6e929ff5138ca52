#pragma once
// The kinematics file: what the off-screen renderer draws (docs/file-formats.md,
// "Kinematics"). An HDF5 file with the geometry once and, per output frame, the pose of
// every body in the reference space and the positions of the nodes of deforming surfaces.
//
// The writer collects appended frames in memory and writes them in blocks (at most a chunk:
// one hyperslab write per dataset per block) when a block fills, at Flush and at Close;
// Flush also hands the file's state to the operating system (H5Fflush), so that a run that
// stops early can be read up to its last flushed frame (a run flushes once a second of
// wall time, and closes the file at its end).
// HDF5 is an implementation detail: no HDF5 type or header appears here, and the library is
// linked privately. Opening a writer or reading a file turns off HDF5's automatic printing
// of its error stack for the process (H5Eset_auto); failures come back as our messages.

#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "manikin/core/read_result.h"

namespace manikin {

// A rigid pose as stored in the file: 7 doubles with no padding, so that an array of poses
// is one (n x 7) block.
struct KinematicsPose {
  std::array<double, 3> p{0, 0, 0};     // [m] position of the frame's origin
  std::array<double, 4> q{1, 0, 0, 0};  // [-] unit quaternion w x y z of its orientation
};
static_assert(sizeof(KinematicsPose) == 7 * sizeof(double));

struct KinematicsBody {
  std::string name;    // full name, e.g. "/Ped/Head_bod"
  std::string system;  // the system it belongs to, e.g. "Ped"
};

// Surfaces are attached to a body (index into KinematicsGeometry::bodies) or, with body -1,
// to the reference space. Their frame S is given in the body frame B (X_BS).
struct KinematicsEllipsoid {
  std::string name;                          // e.g. "/Ped/Head_ell"
  int body = -1;                             // body index or -1 (reference space)
  KinematicsPose X_BS;                       // pose of the surface frame in the body frame
  std::array<double, 3> semi_axes{0, 0, 0};  // [m] a b c along the x y z axes of S
  double degree = 2;                         // [-] hyper-ellipsoid degree n (2 = ellipsoid)
};

struct KinematicsPlane {
  std::string name;
  int body = -1;
  std::array<std::array<double, 3>, 3> points{};  // [m] POINT_1..POINT_3 in body coordinates
};

struct KinematicsCylinder {
  std::string name;
  int body = -1;
  KinematicsPose X_BS;  // pose of the surface frame; the axis is its z axis, centred on its origin
  double radius = 0;    // [m]
  double length = 0;    // [m] along z
};

// Nodes whose positions are stored per frame (facet surfaces, belts). The nodes of all node
// sets together form one list per frame, in the order of the node sets.
struct KinematicsNodeSet {
  std::string name;                           // e.g. "/Car/Seat_fac" or "/Belt/Lap_blt"
  int node_count = 0;                         // nodes in this set
  std::vector<std::array<int, 3>> triangles;  // node indices within the set (may be empty)
};

// A named group of surfaces (the deck's GROUP_MB, the contact groups): the renderer can
// colour by them. Members are surface names as in the ellipsoid, plane and cylinder lists.
struct KinematicsSurfaceGroup {
  std::string name;  // e.g. "/Ped/Head_gmb"
  std::vector<std::string> surfaces;
};

struct KinematicsGeometry {
  std::vector<KinematicsBody> bodies;
  std::vector<KinematicsEllipsoid> ellipsoids;
  std::vector<KinematicsPlane> planes;
  std::vector<KinematicsCylinder> cylinders;
  std::vector<KinematicsNodeSet> node_sets;
  std::vector<KinematicsSurfaceGroup> groups;  // optional in the file (absent: none)

  // Nodes over all node sets.
  size_t TotalNodeCount() const;
};

struct KinematicsFrame {
  double time = 0;                          // [s]
  std::vector<KinematicsPose> X_WB;         // pose of each body in the reference space (nbody)
  std::vector<std::array<double, 3>> p_WN;  // [m] node positions in the reference space (nnode)
};

struct KinematicsFile {
  int version = 1;    // format version
  std::string deck;   // path of the deck that was run
  std::string title;  // the run's title
  KinematicsGeometry geometry;
  std::vector<KinematicsFrame> frames;
};

// Writes a kinematics file frame by frame.
//
// HDF5 failures (cannot create, disk full) are returned as messages. Misuse throws:
// Append before Open (std::logic_error); geometry with a body index out of range, a
// negative node count or a triangle node outside its set, an Append with the wrong number
// of poses or nodes, or a time that is not finite or not after the previous frame's
// (std::invalid_argument).
class KinematicsWriter {
 public:
  KinematicsWriter();
  ~KinematicsWriter();  // closes the file
  KinematicsWriter(KinematicsWriter&&) noexcept;
  KinematicsWriter& operator=(KinematicsWriter&&) noexcept;

  // Creates (or truncates) `path` and writes the attributes and the geometry. "" on success.
  std::string Open(const std::string& path, const std::string& deck, const std::string& title,
                   const KinematicsGeometry& geometry);
  // Appends one frame: a pose per body and a position per node. A reader (or a process
  // that dies) sees it after the next Flush or Close.
  std::string Append(double time, std::span<const KinematicsPose> X_WB,
                     std::span<const std::array<double, 3>> p_WN = {});
  // Flushes the file: every appended frame becomes readable, also after a kill. "" on
  // success.
  std::string Flush();
  // Closes the file; "" when every write succeeded.
  std::string Close();

  bool is_open() const;
  size_t frame_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reads a kinematics file up to its last complete frame. Never throws on a bad file: a
// missing file, a file that is not HDF5, another format or version, or inconsistent sizes
// give an error such as `run.h5: error: /frames/body_pose has 59 bodies per frame;
// /geometry/bodies lists 60`.
ReadResult<KinematicsFile> ReadKinematicsFile(const std::string& path);

}  // namespace manikin
