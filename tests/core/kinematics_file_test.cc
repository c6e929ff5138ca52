#include "manikin/core/kinematics_file.h"

#include <gtest/gtest.h>
#include <hdf5.h>  // only to make malformed files; the library's header has no HDF5 in it
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "test_util.h"

namespace manikin {
namespace {

using testing::TempDir;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

KinematicsGeometry SmallGeometry() {
  KinematicsGeometry g;
  g.bodies = {{"/Ped/Pelvis_bod", "Ped"}, {"/Ped/Head_bod", "Ped"}, {"/Car/Hood_bod", "Car"}};
  g.ellipsoids = {{"/Ped/Head_ell", 1, {{0, 0, 0.05}, {0.5, 0.5, 0.5, 0.5}}, {0.08, 0.075, 0.1}, 2},
                  {"/Ped/Pelvis_ell", 0, {{0.01, 0, 0}, {1, 0, 0, 0}}, {0.15, 0.2, 0.12}, 4.5},
                  {"/Env/Pole_ell", -1, {{3, 0, 1}, {1, 0, 0, 0}}, {0.1, 0.1, 1}, 2}};
  g.planes = {{"/Env/Road_pla", -1, {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}},
              {"/Car/Hood_pla", 2, {{{0.1, 0.2, 0.3}, {1e-300, -0.0, 5e-324}, {7, 8, 9}}}}};
  g.cylinders = {{"/Car/Apillar_cyl", 2, {{0.5, 0.6, 0.7}, {0, 1, 0, 0}}, 0.04, 0.9}};
  g.node_sets = {{"/Car/Seat_fac", 4, {{0, 1, 2}, {0, 2, 3}}}, {"/Belt/Lap_blt", 2, {}}};
  g.groups = {{"/Ped/Head_gmb", {"/Ped/Head_ell"}},
              {"/Empty_gmb", {}},
              {"/Car/All_gmb", {"/Car/Hood_pla", "/Car/Apillar_cyl"}}};
  return g;
}

// Poses and node positions of frame f, with values that break naive printing.
std::vector<KinematicsPose> Poses(size_t nbody, int f) {
  std::vector<KinematicsPose> p(nbody);
  for (size_t b = 0; b < nbody; ++b) {
    p[b].p = {0.1 * f, 1e-300 * static_cast<double>(b), -0.0};
    const double a = 0.001 * f + static_cast<double>(b);
    p[b].q = {std::cos(a), std::sin(a), 5e-324, std::numeric_limits<double>::max()};
  }
  return p;
}
std::vector<std::array<double, 3>> Nodes(size_t nnode, int f) {
  std::vector<std::array<double, 3>> n(nnode);
  for (size_t i = 0; i < nnode; ++i) n[i] = {1.0 / 3.0 + f, -0.1 * static_cast<double>(i), 1e22};
  return n;
}

void ExpectSameFrame(const KinematicsFrame& got, double time,
                     const std::vector<KinematicsPose>& X_WB,
                     const std::vector<std::array<double, 3>>& p_WN) {
  EXPECT_TRUE(SameBits(got.time, time));
  ASSERT_EQ(got.X_WB.size(), X_WB.size());
  for (size_t b = 0; b < X_WB.size(); ++b) {
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(SameBits(got.X_WB[b].p[k], X_WB[b].p[k]));
    for (int k = 0; k < 4; ++k) EXPECT_TRUE(SameBits(got.X_WB[b].q[k], X_WB[b].q[k]));
  }
  ASSERT_EQ(got.p_WN.size(), p_WN.size());
  for (size_t n = 0; n < p_WN.size(); ++n) {
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(SameBits(got.p_WN[n][k], p_WN[n][k]));
  }
}

void ExpectSameGeometry(const KinematicsGeometry& a, const KinematicsGeometry& b) {
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (size_t i = 0; i < a.bodies.size(); ++i) {
    EXPECT_EQ(a.bodies[i].name, b.bodies[i].name);
    EXPECT_EQ(a.bodies[i].system, b.bodies[i].system);
  }
  ASSERT_EQ(a.ellipsoids.size(), b.ellipsoids.size());
  for (size_t i = 0; i < a.ellipsoids.size(); ++i) {
    EXPECT_EQ(a.ellipsoids[i].name, b.ellipsoids[i].name);
    EXPECT_EQ(a.ellipsoids[i].body, b.ellipsoids[i].body);
    EXPECT_EQ(a.ellipsoids[i].X_BS.p, b.ellipsoids[i].X_BS.p);
    EXPECT_EQ(a.ellipsoids[i].X_BS.q, b.ellipsoids[i].X_BS.q);
    EXPECT_EQ(a.ellipsoids[i].semi_axes, b.ellipsoids[i].semi_axes);
    EXPECT_EQ(a.ellipsoids[i].degree, b.ellipsoids[i].degree);
  }
  ASSERT_EQ(a.planes.size(), b.planes.size());
  for (size_t i = 0; i < a.planes.size(); ++i) {
    EXPECT_EQ(a.planes[i].name, b.planes[i].name);
    EXPECT_EQ(a.planes[i].body, b.planes[i].body);
    for (int k = 0; k < 3; ++k) {
      for (int m = 0; m < 3; ++m)
        EXPECT_TRUE(SameBits(a.planes[i].points[k][m], b.planes[i].points[k][m]));
    }
  }
  ASSERT_EQ(a.cylinders.size(), b.cylinders.size());
  for (size_t i = 0; i < a.cylinders.size(); ++i) {
    EXPECT_EQ(a.cylinders[i].name, b.cylinders[i].name);
    EXPECT_EQ(a.cylinders[i].body, b.cylinders[i].body);
    EXPECT_EQ(a.cylinders[i].X_BS.p, b.cylinders[i].X_BS.p);
    EXPECT_EQ(a.cylinders[i].X_BS.q, b.cylinders[i].X_BS.q);
    EXPECT_EQ(a.cylinders[i].radius, b.cylinders[i].radius);
    EXPECT_EQ(a.cylinders[i].length, b.cylinders[i].length);
  }
  ASSERT_EQ(a.node_sets.size(), b.node_sets.size());
  for (size_t i = 0; i < a.node_sets.size(); ++i) {
    EXPECT_EQ(a.node_sets[i].name, b.node_sets[i].name);
    EXPECT_EQ(a.node_sets[i].node_count, b.node_sets[i].node_count);
    EXPECT_EQ(a.node_sets[i].triangles, b.node_sets[i].triangles);
  }
  ASSERT_EQ(a.groups.size(), b.groups.size());
  for (size_t i = 0; i < a.groups.size(); ++i) {
    EXPECT_EQ(a.groups[i].name, b.groups[i].name);
    EXPECT_EQ(a.groups[i].surfaces, b.groups[i].surfaces);
  }
}

TEST(KinematicsFileTest, WriterAndReaderAgreeBitForBit) {
  TempDir dir;
  const std::string path = dir.path() + "/impact.h5";
  const KinematicsGeometry g = SmallGeometry();
  ASSERT_EQ(g.TotalNodeCount(), 6u);
  KinematicsWriter w;
  ASSERT_EQ(w.Open(path, "models/e_ped_impact.xml", "Pedestrian impact, 40 km/h", g), "");
  const int nframe = 150;  // more than two chunks of frames
  for (int f = 0; f < nframe; ++f) {
    ASSERT_EQ(w.Append(1e-3 * f, Poses(3, f), Nodes(6, f)), "");
  }
  ASSERT_EQ(w.Close(), "");

  const ReadResult<KinematicsFile> r = ReadKinematicsFile(path);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r.diagnostics.empty());
  const KinematicsFile& k = *r.value;
  EXPECT_EQ(k.version, 1);
  EXPECT_EQ(k.deck, "models/e_ped_impact.xml");
  EXPECT_EQ(k.title, "Pedestrian impact, 40 km/h");
  ExpectSameGeometry(k.geometry, g);
  ASSERT_EQ(k.frames.size(), static_cast<size_t>(nframe));
  for (int f = 0; f < nframe; ++f) ExpectSameFrame(k.frames[f], 1e-3 * f, Poses(3, f), Nodes(6, f));
}

TEST(KinematicsFileTest, EmptyRunAndEmptyGeometry) {
  TempDir dir;
  const std::string path = dir.path() + "/empty.h5";
  {
    KinematicsWriter w;
    ASSERT_EQ(w.Open(path, "", "", KinematicsGeometry{}), "");
    ASSERT_EQ(w.Close(), "");
  }
  ReadResult<KinematicsFile> r = ReadKinematicsFile(path);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r.value->geometry.bodies.empty());
  EXPECT_TRUE(r.value->frames.empty());
  EXPECT_EQ(r.value->title, "");
  // No bodies but frames: times only.
  {
    KinematicsWriter w;
    ASSERT_EQ(w.Open(path, "d.xml", "t", KinematicsGeometry{}), "");
    ASSERT_EQ(w.Append(0, {}), "");
    ASSERT_EQ(w.Append(1, {}), "");
  }
  r = ReadKinematicsFile(path);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r.value->frames.size(), 2u);
  EXPECT_EQ(r.value->frames[1].time, 1.0);
}

TEST(KinematicsFileTest, ReadableWhileOpenAndAfterDestructionWithoutClose) {
  TempDir dir;
  const std::string path = dir.path() + "/open.h5";
  const KinematicsGeometry g = SmallGeometry();
  {
    KinematicsWriter w;
    ASSERT_EQ(w.Open(path, "d.xml", "open", g), "");
    ReadResult<KinematicsFile> r = ReadKinematicsFile(path);  // geometry, no frames yet
    ASSERT_TRUE(r.ok()) << r.error();
    ExpectSameGeometry(r.value->geometry, g);
    EXPECT_TRUE(r.value->frames.empty());
    for (int f = 0; f < 70; ++f) ASSERT_EQ(w.Append(f * 0.5, Poses(3, f), Nodes(6, f)), "");
    ASSERT_EQ(w.Flush(), "");
    r = ReadKinematicsFile(path);
    ASSERT_TRUE(r.ok()) << r.error();
    ASSERT_EQ(r.value->frames.size(), 70u);
    ExpectSameFrame(r.value->frames[69], 34.5, Poses(3, 69), Nodes(6, 69));
    ASSERT_EQ(w.Append(35, Poses(3, 70), Nodes(6, 70)), "");
    EXPECT_EQ(w.frame_count(), 71u);
  }  // destroyed without Close
  const ReadResult<KinematicsFile> r = ReadKinematicsFile(path);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r.value->frames.size(), 71u);
  ExpectSameFrame(r.value->frames[70], 35, Poses(3, 70), Nodes(6, 70));
}

// Frames are written in blocks of at most a chunk (64 frames of the small geometry, 3 of a
// 3000-node set), at Flush and at Close: every frame reads back, whatever the boundaries.
TEST(KinematicsFileTest, FramesReadBackAcrossBlocksFlushesAndClose) {
  TempDir dir;
  for (const int nnode : {6, 3000}) {
    KinematicsGeometry g = SmallGeometry();
    g.node_sets = {{"/Car/Big_fac", nnode, {}}};
    const size_t n = static_cast<size_t>(nnode);
    const std::string path = dir.path() + "/blocks" + std::to_string(nnode) + ".h5";
    KinematicsWriter w;
    ASSERT_EQ(w.Open(path, "d.xml", "blocks", g), "");
    for (int f = 0; f < 140; ++f) {
      ASSERT_EQ(w.Append(f * 1e-3, Poses(3, f), Nodes(n, f)), "");
      if (f != 100) continue;
      ASSERT_EQ(w.Flush(), "");
      const ReadResult<KinematicsFile> r = ReadKinematicsFile(path);
      ASSERT_TRUE(r.ok()) << r.error();
      EXPECT_EQ(r.value->frames.size(), 101u);
    }
    EXPECT_EQ(w.frame_count(), 140u);
    ASSERT_EQ(w.Close(), "");
    const ReadResult<KinematicsFile> r = ReadKinematicsFile(path);
    ASSERT_TRUE(r.ok()) << r.error();
    ASSERT_EQ(r.value->frames.size(), 140u);
    for (int f : {0, 2, 3, 63, 64, 65, 100, 101, 127, 128, 139})
      ExpectSameFrame(r.value->frames[f], f * 1e-3, Poses(3, f), Nodes(n, f));
  }
}

// A run that dies without closing the file (no destructors, no atexit handlers) can still
// be read up to its last flushed frame; the frames appended after it are not listed.
TEST(KinematicsFileTest, AProcessThatDiesKeepsEveryFlushedFrame) {
  TempDir dir;
  const std::string path = dir.path() + "/killed.h5";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    KinematicsWriter w;
    if (!w.Open(path, "d.xml", "killed", SmallGeometry()).empty()) _exit(2);
    for (int f = 0; f < 105; ++f) {
      if (!w.Append(f * 1e-3, Poses(3, f), Nodes(6, f)).empty()) _exit(3);
      if (f == 99 && !w.Flush().empty()) _exit(4);
    }
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  const ReadResult<KinematicsFile> r = ReadKinematicsFile(path);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r.value->frames.size(), 100u);
  ExpectSameFrame(r.value->frames[99], 99e-3, Poses(3, 99), Nodes(6, 99));
}

// The renderer may open the file while the solver, another process, is still writing it.
TEST(KinematicsFileTest, AnotherProcessReadsWhileTheWriterRuns) {
  TempDir dir;
  const std::string path = dir.path() + "/running.h5";
  int ready[2], go[2];
  ASSERT_EQ(pipe(ready), 0);
  ASSERT_EQ(pipe(go), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    KinematicsWriter w;
    if (!w.Open(path, "d.xml", "running", SmallGeometry()).empty()) _exit(2);
    for (int f = 0; f < 40; ++f) w.Append(f * 1e-3, Poses(3, f), Nodes(6, f));
    if (!w.Flush().empty()) _exit(5);
    char c = 'r';
    if (write(ready[1], &c, 1) != 1 || read(go[0], &c, 1) != 1) _exit(3);
    for (int f = 40; f < 90; ++f) w.Append(f * 1e-3, Poses(3, f), Nodes(6, f));
    _exit(w.Close().empty() ? 0 : 4);
  }
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  ReadResult<KinematicsFile> r = ReadKinematicsFile(path);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r.value->frames.size(), 40u);
  ASSERT_EQ(write(go[1], &c, 1), 1);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  for (int fd : {ready[0], ready[1], go[0], go[1]}) close(fd);
  r = ReadKinematicsFile(path);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r.value->frames.size(), 90u);
  ExpectSameFrame(r.value->frames[89], 89e-3, Poses(3, 89), Nodes(6, 89));
}

// ------------------------------------------------ malformed files

// Writes a valid file with two frames, then lets `edit` change it through the HDF5 API.
template <typename Edit>
std::string EditedFile(const TempDir& dir, const std::string& name, Edit edit) {
  const std::string path = dir.path() + "/" + name;
  {
    KinematicsWriter w;
    EXPECT_EQ(w.Open(path, "d.xml", "t", SmallGeometry()), "");
    EXPECT_EQ(w.Append(0, Poses(3, 0), Nodes(6, 0)), "");
    EXPECT_EQ(w.Append(1, Poses(3, 1), Nodes(6, 1)), "");
  }
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  EXPECT_GE(file, 0);
  edit(file);
  H5Fclose(file);
  return path;
}

void ReplaceIntAttr(hid_t file, const char* name, int value) {
  H5Adelete(file, name);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(file, name, H5T_STD_I32LE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, H5T_NATIVE_INT, &value);
  H5Aclose(attr);
  H5Sclose(space);
}

void ReplaceDoubles(hid_t file, const char* path, std::vector<hsize_t> dims) {
  H5Ldelete(file, path, H5P_DEFAULT);
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t ds =
      H5Dcreate2(file, path, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  std::vector<double> zeros(n, 0.0);
  if (n > 0) H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data());
  H5Dclose(ds);
  H5Sclose(space);
}

TEST(KinematicsFileTest, ClearErrorsForBadFiles) {
  TempDir dir;
  const std::string missing = dir.path() + "/missing.h5";
  EXPECT_EQ(ReadKinematicsFile(missing).error(), missing + ": error: cannot open: no such file");
  EXPECT_EQ(ReadKinematicsFile(dir.path()).error(),
            dir.path() + ": error: cannot open: it is a directory");
  const std::string text = dir.Write("run.h5", "# manikin time-history 1\n");
  EXPECT_EQ(
      ReadKinematicsFile(text).error(),
      text + ": error: not an HDF5 file (a kinematics file is HDF5, see docs/file-formats.md)");
  const std::string empty = dir.Write("empty.h5", "");
  EXPECT_EQ(
      ReadKinematicsFile(empty).error(),
      empty + ": error: not an HDF5 file (a kinematics file is HDF5, see docs/file-formats.md)");

  // An HDF5 file that is not ours.
  const std::string other = dir.path() + "/other.h5";
  H5Fclose(H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  EXPECT_EQ(
      ReadKinematicsFile(other).error(),
      other + ": error: not a Manikin kinematics file: the root group has no 'format' attribute");

  std::string p = EditedFile(dir, "format.h5", [](hid_t f) {
    H5Adelete(f, "format");
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);  // a variable-length string, as h5py writes them
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate2(f, "format", type, space, H5P_DEFAULT, H5P_DEFAULT);
    const char* value = "madymo-kin3";
    H5Awrite(attr, type, &value);
    H5Aclose(attr);
    H5Sclose(space);
    H5Tclose(type);
  });
  EXPECT_EQ(ReadKinematicsFile(p).error(),
            p + ": error: not a Manikin kinematics file: format is 'madymo-kin3', expected "
                "'manikin-kinematics'");

  p = EditedFile(dir, "version.h5", [](hid_t f) { ReplaceIntAttr(f, "version", 2); });
  EXPECT_EQ(
      ReadKinematicsFile(p).error(),
      p + ": error: kinematics format version 2 is not supported (this reader reads version 1)");

  p = EditedFile(dir, "bodies.h5", [](hid_t f) {
    ReplaceDoubles(f, "/frames/body_pose", {2, 2, 7});
  });
  EXPECT_EQ(ReadKinematicsFile(p).error(),
            p + ": error: /frames/body_pose has 2 bodies per frame; /geometry/bodies lists 3");

  p = EditedFile(dir, "frames.h5", [](hid_t f) {
    ReplaceDoubles(f, "/frames/body_pose", {1, 3, 7});
  });
  EXPECT_EQ(ReadKinematicsFile(p).error(),
            p + ": error: /frames/body_pose has 1 frames; /frames/time has 2");

  p = EditedFile(dir, "shape.h5", [](hid_t f) {
    ReplaceDoubles(f, "/geometry/ellipsoids/pose", {3, 6});
  });
  EXPECT_EQ(ReadKinematicsFile(p).error(),
            p + ": error: /geometry/ellipsoids/pose has shape (3 x 6); expected (3 x 7)");

  p = EditedFile(dir, "nodes.h5", [](hid_t f) {
    ReplaceDoubles(f, "/frames/node_position", {2, 5, 3});
  });
  EXPECT_EQ(ReadKinematicsFile(p).error(),
            p + ": error: /frames/node_position has 5 nodes per frame; the node sets in "
                "/geometry/node_sets have 6");

  p = EditedFile(dir, "missing.h5",
                 [](hid_t f) { H5Ldelete(f, "/geometry/cylinders", H5P_DEFAULT); });
  EXPECT_EQ(ReadKinematicsFile(p).error(), p + ": error: missing dataset /geometry/cylinders/name");

  p = EditedFile(dir, "body.h5", [](hid_t f) {
    const hid_t ds = H5Dopen2(f, "/geometry/ellipsoids/body", H5P_DEFAULT);
    const int body[3] = {1, 3, -1};
    H5Dwrite(ds, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, body);
    H5Dclose(ds);
  });
  EXPECT_EQ(ReadKinematicsFile(p).error(),
            p + ": error: /geometry/ellipsoids/body[1] is 3; /geometry/bodies lists 3 bodies");

  p = EditedFile(dir, "time.h5", [](hid_t f) {
    const hid_t ds = H5Dopen2(f, "/frames/time", H5P_DEFAULT);
    const double time[2] = {1, 1};
    H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, time);
    H5Dclose(ds);
  });
  EXPECT_EQ(ReadKinematicsFile(p).error(),
            p + ": error: /frames/time[1] is not finite or not after the previous frame's time");
}

// A file cut short (a copy that stopped, a full disk) gives an error, never a crash.
TEST(KinematicsFileTest, CutFilesGiveAnError) {
  TempDir dir;
  const std::string path = dir.path() + "/cut.h5";
  {
    KinematicsWriter w;
    ASSERT_EQ(w.Open(path, "d.xml", "t", SmallGeometry()), "");
    for (int f = 0; f < 10; ++f) ASSERT_EQ(w.Append(f, Poses(3, f), Nodes(6, f)), "");
  }
  const auto size = std::filesystem::file_size(path);
  for (const auto keep : {size - 1, size / 2, decltype(size){100}, decltype(size){7}}) {
    std::filesystem::copy_file(path, path + ".cut",
                               std::filesystem::copy_options::overwrite_existing);
    std::filesystem::resize_file(path + ".cut", keep);
    const ReadResult<KinematicsFile> r = ReadKinematicsFile(path + ".cut");
    EXPECT_FALSE(r.ok()) << keep;
    EXPECT_NE(r.error(), "") << keep;
  }
}

TEST(KinematicsFileTest, Misuse) {
  TempDir dir;
  KinematicsWriter w;
  EXPECT_THROW(w.Append(0, {}), std::logic_error);
  KinematicsGeometry bad = SmallGeometry();
  bad.ellipsoids[0].body = 3;
  EXPECT_THROW(w.Open(dir.path() + "/a.h5", "", "", bad), std::invalid_argument);
  bad = SmallGeometry();
  bad.node_sets[0].triangles[1][2] = 4;
  EXPECT_THROW(w.Open(dir.path() + "/a.h5", "", "", bad), std::invalid_argument);
  const std::string no_dir = dir.path() + "/no/such/dir.h5";
  EXPECT_EQ(w.Open(no_dir, "", "", SmallGeometry()).substr(0, 14 + no_dir.size()),
            "cannot create " + no_dir);
  EXPECT_FALSE(w.is_open());
  ASSERT_EQ(w.Open(dir.path() + "/a.h5", "", "", SmallGeometry()), "");
  EXPECT_THROW(w.Append(0, Poses(2, 0), Nodes(6, 0)), std::invalid_argument);
  EXPECT_THROW(w.Append(0, Poses(3, 0), Nodes(5, 0)), std::invalid_argument);
  ASSERT_EQ(w.Append(0, Poses(3, 0), Nodes(6, 0)), "");
  EXPECT_THROW(w.Append(0, Poses(3, 0), Nodes(6, 0)), std::invalid_argument);
  EXPECT_THROW(w.Append(std::nan(""), Poses(3, 0), Nodes(6, 0)), std::invalid_argument);
  // A moved-from writer is closed; the moved-to one keeps writing.
  KinematicsWriter moved = std::move(w);
  ASSERT_EQ(moved.Append(1, Poses(3, 1), Nodes(6, 1)), "");
  EXPECT_EQ(moved.Close(), "");
  const ReadResult<KinematicsFile> r = ReadKinematicsFile(dir.path() + "/a.h5");
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r.value->frames.size(), 2u);
}

}  // namespace
}  // namespace manikin
