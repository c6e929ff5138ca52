// The kinematics file in HDF5 (docs/file-formats.md, "Kinematics"). The only translation
// unit that includes hdf5.h.
//
// Layout (version 1):
//   /                      attributes format = "manikin-kinematics", version = 1, deck, title
//   /geometry/bodies       name (nbody) string, system (nbody) string
//   /geometry/ellipsoids   name, body (int32), pose (n x 7), semi_axes (n x 3), degree (n)
//   /geometry/planes       name, body, points (n x 3 x 3)
//   /geometry/cylinders    name, body, pose (n x 7), radius (n), length (n)
//   /geometry/node_sets    name, node_count (int32), triangle_count (int32), triangles (t x 3)
//   /geometry/groups       name, member_count (int32), members (sum of counts) string;
//                          optional (files without it have no groups)
//   /frames                time (nframe), body_pose (nframe x nbody x 7),
//                          node_position (nframe x nnode x 3); extendible along frames

#include "manikin/core/kinematics_file.h"

#include <hdf5.h>

#include "hdf5_handle.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <utility>

namespace manikin {

namespace {

constexpr const char* kFormatName = "manikin-kinematics";
constexpr int kFormatVersion = 1;
// Frames per chunk of the extendible datasets, at most; fewer when a frame is so large that
// a chunk would exceed kMaxChunkBytes and no longer fit a reader's chunk cache (1 MiB by
// default). Fewer frames per chunk make appending slower (more chunk-index updates).
constexpr hsize_t kChunkFrames = 64;
constexpr hsize_t kMaxChunkBytes = hsize_t{256} * 1024;

using namespace hdf5;  // NOLINT(google-build-using-namespace): the private HDF5 helpers

// ---------------------------------------------------------------- writing helpers

Hid MakeGroup(hid_t loc, const char* name) {
  return Group(Check(H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     std::string("cannot create group ") + name));
}

// A fixed-length string type holding `size` bytes, padded with NULs.
Hid StringType(size_t size) {
  Hid t = Type(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), std::max<size_t>(size, 1));
  H5Tset_strpad(t.get(), H5T_STR_NULLPAD);
  return t;
}

void WriteStringAttr(hid_t loc, const char* name, const std::string& value) {
  Hid type = StringType(value.size());
  Hid space = Space(H5Screate(H5S_SCALAR));
  Hid attr = Attr(Check(H5Acreate2(loc, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                        std::string("cannot create attribute ") + name));
  std::string buf = value;
  buf.resize(std::max<size_t>(value.size(), 1), '\0');
  Check(H5Awrite(attr.get(), type.get(), buf.data()), "cannot write attribute", name);
}

void WriteIntAttr(hid_t loc, const char* name, int value) {
  Hid space = Space(H5Screate(H5S_SCALAR));
  Hid attr = Attr(Check(H5Acreate2(loc, name, H5T_STD_I32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                        std::string("cannot create attribute ") + name));
  Check(H5Awrite(attr.get(), H5T_NATIVE_INT, &value), "cannot write attribute", name);
}

void WriteStrings(hid_t loc, const char* name, const std::vector<std::string>& values) {
  size_t width = 1;
  for (const std::string& s : values) width = std::max(width, s.size());
  std::string buf(values.size() * width, '\0');
  for (size_t i = 0; i < values.size(); ++i)
    std::memcpy(&buf[i * width], values[i].data(), values[i].size());
  Hid type = StringType(width);
  const hsize_t dims[1] = {values.size()};
  Hid space = Space(H5Screate_simple(1, dims, nullptr));
  Hid ds = Dataset(
      Check(H5Dcreate2(loc, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
            std::string("cannot create dataset ") + name));
  if (!values.empty())
    Check(H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "cannot write",
          name);
}

// A fixed-size array dataset of doubles (file type IEEE 64-bit) or ints (32-bit).
void WriteArray(hid_t loc, const char* name, std::vector<hsize_t> dims, const double* data) {
  Hid space = Space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  Hid ds = Dataset(Check(
      H5Dcreate2(loc, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      std::string("cannot create dataset ") + name));
  if (dims[0] > 0)
    Check(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          "cannot write", name);
}
void WriteArray(hid_t loc, const char* name, std::vector<hsize_t> dims, const int* data) {
  Hid space = Space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  Hid ds = Dataset(Check(
      H5Dcreate2(loc, name, H5T_STD_I32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      std::string("cannot create dataset ") + name));
  if (dims[0] > 0)
    Check(H5Dwrite(ds.get(), H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "cannot write",
          name);
}

// An empty dataset of frames: (0 x width x depth) doubles, extendible along the frames.
// A zero width is stored with a maximum of 1 so that the chunk fits the maximum shape.
Hid MakeFrameDataset(hid_t loc, const char* name, const std::vector<hsize_t>& inner) {
  std::vector<hsize_t> dims = {0}, maxdims = {H5S_UNLIMITED}, chunk = {0};
  hsize_t frame_values = 1;
  for (hsize_t n : inner) {
    dims.push_back(n);
    maxdims.push_back(std::max<hsize_t>(n, 1));
    chunk.push_back(std::max<hsize_t>(n, 1));
    frame_values *= std::max<hsize_t>(n, 1);
  }
  chunk[0] = std::clamp<hsize_t>(kMaxChunkBytes / (frame_values * sizeof(double)), 1, kChunkFrames);
  const int rank = static_cast<int>(dims.size());
  Hid space = Space(H5Screate_simple(rank, dims.data(), maxdims.data()));
  Hid dcpl = Plist(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(dcpl.get(), rank, chunk.data());
  // No chunk cache and no fill values: each frame's hyperslab goes straight to its place in
  // the file, so that a flush writes the frames' metadata, not their whole chunks.
  H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER);
  Hid dapl = Plist(H5Pcreate(H5P_DATASET_ACCESS));
  H5Pset_chunk_cache(dapl.get(), 0, 0, H5D_CHUNK_CACHE_W0_DEFAULT);
  return Dataset(
      Check(H5Dcreate2(loc, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(), dapl.get()),
            std::string("cannot create dataset ") + name));
}

// Extends a frame dataset to `frames` frames and writes its last `block` frames from `data`.
void AppendFrames(hid_t ds, const char* name, hsize_t frames, hsize_t block,
                  const std::vector<hsize_t>& inner, const double* data) {
  std::vector<hsize_t> dims = {frames}, start = {frames - block}, count = {block};
  hsize_t values = 1;
  for (hsize_t n : inner) {
    dims.push_back(n);
    start.push_back(0);
    count.push_back(n);
    values *= n;
  }
  Check(H5Dset_extent(ds, dims.data()), "cannot extend", name);
  if (values == 0) return;
  const int rank = static_cast<int>(dims.size());
  Hid file_space = Space(Check(H5Dget_space(ds), std::string("cannot get the space of ") + name));
  Check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr),
        "cannot select a frame of", name);
  Hid mem_space = Space(H5Screate_simple(rank, count.data(), nullptr));
  Check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(), H5P_DEFAULT, data),
        "cannot write", name);
}

// ---------------------------------------------------------------- geometry checks (misuse)

void CheckGeometry(const KinematicsGeometry& g) {
  const int nbody = static_cast<int>(g.bodies.size());
  auto check_body = [&](const char* kind, size_t i, const std::string& name, int body) {
    if (body < -1 || body >= nbody) {
      throw std::invalid_argument("KinematicsWriter::Open: " + std::string(kind) + " " +
                                  std::to_string(i) + " ('" + name + "') has body index " +
                                  std::to_string(body) + "; there are " + std::to_string(nbody) +
                                  " bodies");
    }
  };
  for (size_t i = 0; i < g.ellipsoids.size(); ++i)
    check_body("ellipsoid", i, g.ellipsoids[i].name, g.ellipsoids[i].body);
  for (size_t i = 0; i < g.planes.size(); ++i)
    check_body("plane", i, g.planes[i].name, g.planes[i].body);
  for (size_t i = 0; i < g.cylinders.size(); ++i)
    check_body("cylinder", i, g.cylinders[i].name, g.cylinders[i].body);
  for (const KinematicsNodeSet& s : g.node_sets) {
    if (s.node_count < 0) {
      throw std::invalid_argument("KinematicsWriter::Open: node set '" + s.name +
                                  "' has node_count " + std::to_string(s.node_count));
    }
    for (const std::array<int, 3>& t : s.triangles) {
      for (int n : t) {
        if (n < 0 || n >= s.node_count) {
          throw std::invalid_argument("KinematicsWriter::Open: a triangle of node set '" + s.name +
                                      "' refers to node " + std::to_string(n) + " of " +
                                      std::to_string(s.node_count));
        }
      }
    }
  }
}

template <typename T, typename F>
std::vector<std::string> Names(const std::vector<T>& items, F name) {
  std::vector<std::string> out;
  out.reserve(items.size());
  for (const T& x : items) out.push_back(name(x));
  return out;
}

void WriteGeometry(hid_t file, const KinematicsGeometry& g) {
  Hid geometry = MakeGroup(file, "geometry");
  {
    Hid grp = MakeGroup(geometry.get(), "bodies");
    WriteStrings(grp.get(), "name",
                 Names(g.bodies, [](const KinematicsBody& b) { return b.name; }));
    WriteStrings(grp.get(), "system",
                 Names(g.bodies, [](const KinematicsBody& b) { return b.system; }));
  }
  {
    Hid grp = MakeGroup(geometry.get(), "ellipsoids");
    const hsize_t n = g.ellipsoids.size();
    std::vector<int> body;
    std::vector<double> pose, axes, degree;
    for (const KinematicsEllipsoid& e : g.ellipsoids) {
      body.push_back(e.body);
      pose.insert(pose.end(), e.X_BS.p.begin(), e.X_BS.p.end());
      pose.insert(pose.end(), e.X_BS.q.begin(), e.X_BS.q.end());
      axes.insert(axes.end(), e.semi_axes.begin(), e.semi_axes.end());
      degree.push_back(e.degree);
    }
    WriteStrings(grp.get(), "name",
                 Names(g.ellipsoids, [](const KinematicsEllipsoid& e) { return e.name; }));
    WriteArray(grp.get(), "body", {n}, body.data());
    WriteArray(grp.get(), "pose", {n, 7}, pose.data());
    WriteArray(grp.get(), "semi_axes", {n, 3}, axes.data());
    WriteArray(grp.get(), "degree", {n}, degree.data());
  }
  {
    Hid grp = MakeGroup(geometry.get(), "planes");
    const hsize_t n = g.planes.size();
    std::vector<int> body;
    std::vector<double> points;
    for (const KinematicsPlane& p : g.planes) {
      body.push_back(p.body);
      for (const std::array<double, 3>& pt : p.points)
        points.insert(points.end(), pt.begin(), pt.end());
    }
    WriteStrings(grp.get(), "name",
                 Names(g.planes, [](const KinematicsPlane& p) { return p.name; }));
    WriteArray(grp.get(), "body", {n}, body.data());
    WriteArray(grp.get(), "points", {n, 3, 3}, points.data());
  }
  {
    Hid grp = MakeGroup(geometry.get(), "cylinders");
    const hsize_t n = g.cylinders.size();
    std::vector<int> body;
    std::vector<double> pose, radius, length;
    for (const KinematicsCylinder& c : g.cylinders) {
      body.push_back(c.body);
      pose.insert(pose.end(), c.X_BS.p.begin(), c.X_BS.p.end());
      pose.insert(pose.end(), c.X_BS.q.begin(), c.X_BS.q.end());
      radius.push_back(c.radius);
      length.push_back(c.length);
    }
    WriteStrings(grp.get(), "name",
                 Names(g.cylinders, [](const KinematicsCylinder& c) { return c.name; }));
    WriteArray(grp.get(), "body", {n}, body.data());
    WriteArray(grp.get(), "pose", {n, 7}, pose.data());
    WriteArray(grp.get(), "radius", {n}, radius.data());
    WriteArray(grp.get(), "length", {n}, length.data());
  }
  {
    Hid grp = MakeGroup(geometry.get(), "node_sets");
    const hsize_t n = g.node_sets.size();
    std::vector<int> node_count, triangle_count, triangles;
    for (const KinematicsNodeSet& s : g.node_sets) {
      node_count.push_back(s.node_count);
      triangle_count.push_back(static_cast<int>(s.triangles.size()));
      for (const std::array<int, 3>& t : s.triangles)
        triangles.insert(triangles.end(), t.begin(), t.end());
    }
    WriteStrings(grp.get(), "name",
                 Names(g.node_sets, [](const KinematicsNodeSet& s) { return s.name; }));
    WriteArray(grp.get(), "node_count", {n}, node_count.data());
    WriteArray(grp.get(), "triangle_count", {n}, triangle_count.data());
    WriteArray(grp.get(), "triangles", {triangles.size() / 3, 3}, triangles.data());
  }
  {
    Hid grp = MakeGroup(geometry.get(), "groups");
    const hsize_t n = g.groups.size();
    std::vector<int> count;
    std::vector<std::string> members;
    for (const KinematicsSurfaceGroup& s : g.groups) {
      count.push_back(static_cast<int>(s.surfaces.size()));
      members.insert(members.end(), s.surfaces.begin(), s.surfaces.end());
    }
    WriteStrings(grp.get(), "name",
                 Names(g.groups, [](const KinematicsSurfaceGroup& s) { return s.name; }));
    WriteArray(grp.get(), "member_count", {n}, count.data());
    WriteStrings(grp.get(), "members", members);
  }
}

// ---------------------------------------------------------------- reading helpers

// True when every component of the absolute `path` exists.
bool Exists(hid_t file, const std::string& path) {
  size_t pos = 0;
  while ((pos = path.find('/', pos + 1)) != std::string::npos) {
    if (H5Lexists(file, path.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0;
}

Hid OpenDataset(hid_t file, const std::string& path) {
  if (!Exists(file, path)) Fail("missing dataset " + path);
  return Dataset(Check(H5Dopen2(file, path.c_str(), H5P_DEFAULT), "cannot open dataset " + path));
}

std::vector<hsize_t> Dims(hid_t ds, const std::string& path) {
  Hid space = Space(Check(H5Dget_space(ds), "cannot get the space of " + path));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) Fail("cannot get the rank of " + path + Hdf5Detail());
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

std::string DimsText(const std::vector<hsize_t>& dims) {
  std::string s = "(";
  for (size_t i = 0; i < dims.size(); ++i) s += (i ? " x " : "") + std::to_string(dims[i]);
  return s + ")";
}

// Checks the shape of a dataset: `expected` with 0 entries meaning "any".
std::vector<hsize_t> CheckShape(hid_t ds, const std::string& path,
                                const std::vector<hsize_t>& expected, const std::string& what) {
  std::vector<hsize_t> dims = Dims(ds, path);
  bool ok = dims.size() == expected.size();
  for (size_t i = 0; ok && i < dims.size(); ++i) ok = expected[i] == 0 || dims[i] == expected[i];
  if (!ok) Fail(path + " has shape " + DimsText(dims) + "; expected " + what);
  return dims;
}

// Reads a whole numeric dataset of `count` values, converting to double or int.
template <typename T>
std::vector<T> ReadAll(hid_t ds, const std::string& path, hsize_t count) {
  std::vector<T> out(count);
  if (count == 0) return out;
  const hid_t mem = std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT;
  Hid type = Type(Check(H5Dget_type(ds), "cannot get the type of " + path));
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) Fail(path + " does not hold numbers");
  Check(H5Dread(ds, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "cannot read", path);
  return out;
}

// Reads the first `frames` frames of a frame dataset.
std::vector<double> ReadFrames(hid_t ds, const std::string& path, const std::vector<hsize_t>& dims,
                               hsize_t frames) {
  hsize_t per_frame = 1;
  for (size_t i = 1; i < dims.size(); ++i) per_frame *= dims[i];
  std::vector<double> out(frames * per_frame);
  if (out.empty()) return out;
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  count[0] = frames;
  Hid file_space = Space(Check(H5Dget_space(ds), "cannot get the space of " + path));
  Check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr),
        "cannot select the frames of", path);
  Hid mem_space = Space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
  Check(H5Dread(ds, H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(), H5P_DEFAULT, out.data()),
        "cannot read", path);
  return out;
}

// Strings of a dataset or attribute `obj` with type `type` and `count` elements, fixed-length
// or variable-length. `read` performs the read into a buffer with a memory type.
template <typename ReadFn>
std::vector<std::string> ReadStringsWith(hid_t type, size_t count, const std::string& what,
                                         ReadFn read) {
  if (H5Tget_class(type) != H5T_STRING) Fail(what + " does not hold strings");
  std::vector<std::string> out;
  out.reserve(count);
  if (count == 0) return out;
  if (H5Tis_variable_str(type) > 0) {
    Hid mem = Type(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), H5T_VARIABLE);
    std::vector<char*> ptrs(count, nullptr);
    if (read(mem.get(), ptrs.data()) < 0) Fail("cannot read " + what + Hdf5Detail());
    for (char* p : ptrs) {
      out.emplace_back(p != nullptr ? p : "");
      H5free_memory(p);
    }
    return out;
  }
  const size_t width = H5Tget_size(type);
  if (width == 0) Fail("cannot read " + what + Hdf5Detail());
  Hid mem = StringType(width);
  std::string buf(count * width, '\0');
  if (read(mem.get(), buf.data()) < 0) Fail("cannot read " + what + Hdf5Detail());
  for (size_t i = 0; i < count; ++i) {
    const std::string_view s(&buf[i * width], width);
    out.emplace_back(s.substr(0, s.find('\0')));
  }
  return out;
}

std::vector<std::string> ReadStrings(hid_t file, const std::string& path, hsize_t count) {
  Hid ds = OpenDataset(file, path);
  CheckShape(ds.get(), path, {count}, "(" + std::to_string(count) + ")");
  Hid type = Type(Check(H5Dget_type(ds.get()), "cannot get the type of " + path));
  return ReadStringsWith(type.get(), count, path, [&](hid_t mem, void* buf) {
    return H5Dread(ds.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
  });
}

// A scalar attribute of the root group, or nullopt when it does not exist.
std::optional<Hid> OpenRootAttr(hid_t file, const char* name) {
  if (H5Aexists(file, name) <= 0) return std::nullopt;
  return Attr(
      Check(H5Aopen(file, name, H5P_DEFAULT), std::string("cannot open attribute ") + name));
}

std::optional<std::string> ReadStringAttr(hid_t file, const char* name) {
  std::optional<Hid> attr = OpenRootAttr(file, name);
  if (!attr) return std::nullopt;
  Hid type = Type(
      Check(H5Aget_type(attr->get()), std::string("cannot get the type of attribute ") + name));
  Hid space = Space(
      Check(H5Aget_space(attr->get()), std::string("cannot get the space of attribute ") + name));
  if (H5Sget_simple_extent_npoints(space.get()) != 1)
    Fail(std::string("attribute ") + name + " is not a single value");
  const std::vector<std::string> v =
      ReadStringsWith(type.get(), 1, std::string("attribute ") + name,
                      [&](hid_t mem, void* buf) { return H5Aread(attr->get(), mem, buf); });
  return v[0];
}

// ---------------------------------------------------------------- reader

class Reader {
 public:
  explicit Reader(hid_t file) : file_(file) {}

  KinematicsFile Read() {
    KinematicsFile k;
    ReadAttributes(k);
    ReadGeometry(k.geometry);
    ReadFrameData(k);
    return k;
  }

 private:
  void ReadAttributes(KinematicsFile& k) {
    const std::optional<std::string> format = ReadStringAttr(file_, "format");
    if (!format) Fail("not a Manikin kinematics file: the root group has no 'format' attribute");
    if (*format != kFormatName) {
      Fail("not a Manikin kinematics file: format is '" + *format + "', expected '" + kFormatName +
           "'");
    }
    std::optional<Hid> version = OpenRootAttr(file_, "version");
    if (!version) Fail("the root group has no 'version' attribute");
    Hid type = Type(Check(H5Aget_type(version->get()), "cannot get the type of attribute version"));
    if (H5Tget_class(type.get()) != H5T_INTEGER) Fail("the 'version' attribute is not an integer");
    Hid space =
        Space(Check(H5Aget_space(version->get()), "cannot get the space of attribute version"));
    if (H5Sget_simple_extent_npoints(space.get()) != 1)
      Fail("the 'version' attribute is not a single value");
    Check(H5Aread(version->get(), H5T_NATIVE_INT, &k.version), "cannot read attribute", "version");
    if (k.version != kFormatVersion) {
      Fail("kinematics format version " + std::to_string(k.version) +
           " is not supported (this reader reads version " + std::to_string(kFormatVersion) + ")");
    }
    k.deck = ReadStringAttr(file_, "deck").value_or("");
    k.title = ReadStringAttr(file_, "title").value_or("");
  }

  // Opens `path`, checks that it is 1-D and returns its length.
  hsize_t Length(const std::string& path) {
    Hid ds = OpenDataset(file_, path);
    return CheckShape(ds.get(), path, {0}, "a list")[0];
  }

  template <typename T>
  std::vector<T> Numbers(const std::string& path, const std::vector<hsize_t>& shape) {
    Hid ds = OpenDataset(file_, path);
    std::string want = DimsText(shape);
    CheckShape(ds.get(), path, shape, want);
    hsize_t count = 1;
    for (hsize_t n : shape) count *= n;
    return ReadAll<T>(ds.get(), path, count);
  }

  void CheckBodies(const std::string& path, const std::vector<int>& body, size_t nbody) {
    for (size_t i = 0; i < body.size(); ++i) {
      if (body[i] < -1 || body[i] >= static_cast<int>(nbody)) {
        Fail(path + "[" + std::to_string(i) + "] is " + std::to_string(body[i]) +
             "; /geometry/bodies lists " + std::to_string(nbody) + " bodies");
      }
    }
  }

  static KinematicsPose Pose(const std::vector<double>& v, size_t i) {
    KinematicsPose p;
    std::copy_n(&v[i * 7], 3, p.p.begin());
    std::copy_n(&v[i * 7 + 3], 4, p.q.begin());
    return p;
  }

  void ReadGeometry(KinematicsGeometry& g) {
    // Bodies.
    const hsize_t nbody = Length("/geometry/bodies/name");
    const std::vector<std::string> body_names = ReadStrings(file_, "/geometry/bodies/name", nbody);
    const std::vector<std::string> systems = ReadStrings(file_, "/geometry/bodies/system", nbody);
    for (hsize_t i = 0; i < nbody; ++i) g.bodies.push_back({body_names[i], systems[i]});

    // Ellipsoids.
    {
      const std::string d = "/geometry/ellipsoids/";
      const hsize_t n = Length(d + "name");
      const auto names = ReadStrings(file_, d + "name", n);
      const auto body = Numbers<int>(d + "body", {n});
      const auto pose = Numbers<double>(d + "pose", {n, 7});
      const auto axes = Numbers<double>(d + "semi_axes", {n, 3});
      const auto degree = Numbers<double>(d + "degree", {n});
      CheckBodies(d + "body", body, nbody);
      for (hsize_t i = 0; i < n; ++i) {
        KinematicsEllipsoid e{names[i],
                              body[i],
                              Pose(pose, i),
                              {axes[i * 3], axes[i * 3 + 1], axes[i * 3 + 2]},
                              degree[i]};
        g.ellipsoids.push_back(std::move(e));
      }
    }
    // Planes.
    {
      const std::string d = "/geometry/planes/";
      const hsize_t n = Length(d + "name");
      const auto names = ReadStrings(file_, d + "name", n);
      const auto body = Numbers<int>(d + "body", {n});
      const auto points = Numbers<double>(d + "points", {n, 3, 3});
      CheckBodies(d + "body", body, nbody);
      for (hsize_t i = 0; i < n; ++i) {
        KinematicsPlane p{names[i], body[i], {}};
        for (size_t k = 0; k < 3; ++k) std::copy_n(&points[i * 9 + k * 3], 3, p.points[k].begin());
        g.planes.push_back(std::move(p));
      }
    }
    // Cylinders.
    {
      const std::string d = "/geometry/cylinders/";
      const hsize_t n = Length(d + "name");
      const auto names = ReadStrings(file_, d + "name", n);
      const auto body = Numbers<int>(d + "body", {n});
      const auto pose = Numbers<double>(d + "pose", {n, 7});
      const auto radius = Numbers<double>(d + "radius", {n});
      const auto length = Numbers<double>(d + "length", {n});
      CheckBodies(d + "body", body, nbody);
      for (hsize_t i = 0; i < n; ++i)
        g.cylinders.push_back({names[i], body[i], Pose(pose, i), radius[i], length[i]});
    }
    // Node sets.
    {
      const std::string d = "/geometry/node_sets/";
      const hsize_t n = Length(d + "name");
      const auto names = ReadStrings(file_, d + "name", n);
      const auto node_count = Numbers<int>(d + "node_count", {n});
      const auto triangle_count = Numbers<int>(d + "triangle_count", {n});
      hsize_t ntri = 0;
      for (hsize_t i = 0; i < n; ++i) {
        if (node_count[i] < 0 || triangle_count[i] < 0) {
          Fail(d + "node_count or triangle_count of node set " + std::to_string(i) +
               " is negative");
        }
        ntri += static_cast<hsize_t>(triangle_count[i]);
      }
      const auto triangles = Numbers<int>(d + "triangles", {ntri, 3});
      size_t t = 0;
      for (hsize_t i = 0; i < n; ++i) {
        KinematicsNodeSet s{names[i], node_count[i], {}};
        for (int k = 0; k < triangle_count[i]; ++k, ++t) {
          std::array<int, 3> tri{triangles[t * 3], triangles[t * 3 + 1], triangles[t * 3 + 2]};
          for (int node : tri) {
            if (node < 0 || node >= s.node_count) {
              Fail(d + "triangles row " + std::to_string(t) + " refers to node " +
                   std::to_string(node) + " of node set '" + s.name + "', which has " +
                   std::to_string(s.node_count) + " nodes");
            }
          }
          s.triangles.push_back(tri);
        }
        g.node_sets.push_back(std::move(s));
      }
    }
    // Surface groups (optional).
    if (Exists(file_, "/geometry/groups/name")) {
      const std::string d = "/geometry/groups/";
      const hsize_t n = Length(d + "name");
      const auto names = ReadStrings(file_, d + "name", n);
      const auto count = Numbers<int>(d + "member_count", {n});
      hsize_t total = 0;
      for (hsize_t i = 0; i < n; ++i) {
        if (count[i] < 0) Fail(d + "member_count of group " + std::to_string(i) + " is negative");
        total += static_cast<hsize_t>(count[i]);
      }
      const auto members = ReadStrings(file_, d + "members", total);
      size_t m = 0;
      for (hsize_t i = 0; i < n; ++i) {
        KinematicsSurfaceGroup s{names[i], {}};
        for (int k = 0; k < count[i]; ++k) s.surfaces.push_back(members[m++]);
        g.groups.push_back(std::move(s));
      }
    }
  }

  // The frames: /frames/time is written last in every frame, so its length is the number of
  // complete frames; the other frame datasets must hold at least as many.
  void ReadFrameData(KinematicsFile& k) {
    const size_t nbody = k.geometry.bodies.size(), nnode = k.geometry.TotalNodeCount();
    Hid time_ds = OpenDataset(file_, "/frames/time");
    const hsize_t nframe = CheckShape(time_ds.get(), "/frames/time", {0}, "a list")[0];
    const std::vector<double> time = ReadAll<double>(time_ds.get(), "/frames/time", nframe);

    Hid pose_ds = OpenDataset(file_, "/frames/body_pose");
    const std::vector<hsize_t> pose_dims = Dims(pose_ds.get(), "/frames/body_pose");
    if (pose_dims.size() != 3 || pose_dims[2] != 7) {
      Fail("/frames/body_pose has shape " + DimsText(pose_dims) +
           "; expected (frames x bodies x 7)");
    }
    if (pose_dims[1] != nbody) {
      Fail("/frames/body_pose has " + std::to_string(pose_dims[1]) +
           " bodies per frame; /geometry/bodies lists " + std::to_string(nbody));
    }
    if (pose_dims[0] < nframe) {
      Fail("/frames/body_pose has " + std::to_string(pose_dims[0]) + " frames; /frames/time has " +
           std::to_string(nframe));
    }
    Hid node_ds = OpenDataset(file_, "/frames/node_position");
    const std::vector<hsize_t> node_dims = Dims(node_ds.get(), "/frames/node_position");
    if (node_dims.size() != 3 || node_dims[2] != 3) {
      Fail("/frames/node_position has shape " + DimsText(node_dims) +
           "; expected (frames x nodes x 3)");
    }
    if (node_dims[1] != nnode) {
      Fail("/frames/node_position has " + std::to_string(node_dims[1]) +
           " nodes per frame; the node sets in /geometry/node_sets have " + std::to_string(nnode));
    }
    if (node_dims[0] < nframe) {
      Fail("/frames/node_position has " + std::to_string(node_dims[0]) +
           " frames; /frames/time has " + std::to_string(nframe));
    }
    const std::vector<double> poses =
        ReadFrames(pose_ds.get(), "/frames/body_pose", pose_dims, nframe);
    const std::vector<double> nodes =
        ReadFrames(node_ds.get(), "/frames/node_position", node_dims, nframe);

    k.frames.resize(nframe);
    for (hsize_t f = 0; f < nframe; ++f) {
      KinematicsFrame& frame = k.frames[f];
      frame.time = time[f];
      if (!std::isfinite(time[f]) || (f > 0 && !(time[f] > time[f - 1]))) {
        Fail("/frames/time[" + std::to_string(f) +
             "] is not finite or not after the previous frame's time");
      }
      frame.X_WB.resize(nbody);
      for (size_t b = 0; b < nbody; ++b) frame.X_WB[b] = Pose(poses, f * nbody + b);
      frame.p_WN.resize(nnode);
      for (size_t n = 0; n < nnode; ++n)
        std::copy_n(&nodes[(f * nnode + n) * 3], 3, frame.p_WN[n].begin());
    }
  }

  hid_t file_;
};

}  // namespace

size_t KinematicsGeometry::TotalNodeCount() const {
  size_t n = 0;
  for (const KinematicsNodeSet& s : node_sets) n += static_cast<size_t>(std::max(s.node_count, 0));
  return n;
}

// ---------------------------------------------------------------- writer

struct KinematicsWriter::Impl {
  Hid file;
  Hid time, body_pose, node_position;
  std::string path;
  std::string error;  // the first failure; sticky
  size_t nbody = 0, nnode = 0;
  size_t frames = 0;  // appended
  double last_time = 0;
  // The frames appended since the last write to the file, written as one block (one
  // hyperslab per dataset) at Flush, at Close or when `block_frames` are pending.
  size_t written = 0;       // frames in the file
  size_t block_frames = 1;  // at most as many as a chunk of the largest dataset holds
  std::vector<double> pending_pose, pending_node, pending_time;

  // Writes the pending frames: poses and nodes first, the time last, so that the length of
  // /frames/time counts complete frames. "" or the sticky error.
  std::string WritePending();
};

std::string KinematicsWriter::Impl::WritePending() {
  if (!error.empty() || written == frames) return error;
  const hsize_t n = frames, block = frames - written;
  try {
    AppendFrames(body_pose.get(), "/frames/body_pose", n, block, {nbody, 7}, pending_pose.data());
    AppendFrames(node_position.get(), "/frames/node_position", n, block, {nnode, 3},
                 pending_node.data());
    AppendFrames(time.get(), "/frames/time", n, block, {}, pending_time.data());
  } catch (const Failure& f) {
    error = "cannot write " + path + ": " + f.message;
    return error;
  }
  written = frames;
  pending_pose.clear();
  pending_node.clear();
  pending_time.clear();
  return "";
}

KinematicsWriter::KinematicsWriter() : impl_(std::make_unique<Impl>()) {}
KinematicsWriter::~KinematicsWriter() {
  if (impl_) Close();
}
KinematicsWriter::KinematicsWriter(KinematicsWriter&&) noexcept = default;
KinematicsWriter& KinematicsWriter::operator=(KinematicsWriter&&) noexcept = default;

bool KinematicsWriter::is_open() const { return impl_ && impl_->file.ok(); }
size_t KinematicsWriter::frame_count() const { return impl_ ? impl_->frames : 0; }

std::string KinematicsWriter::Open(const std::string& path, const std::string& deck,
                                   const std::string& title, const KinematicsGeometry& geometry) {
  CheckGeometry(geometry);
  if (!impl_) impl_ = std::make_unique<Impl>();
  Close();
  Impl& m = *impl_;
  m = Impl{};
  m.path = path;
  m.nbody = geometry.bodies.size();
  m.nnode = geometry.TotalNodeCount();
  // A pending block holds at most a chunk of the largest frame dataset (MakeFrameDataset).
  const hsize_t frame_values =
      std::max<hsize_t>(7 * std::max<size_t>(m.nbody, 1), 3 * std::max<size_t>(m.nnode, 1));
  m.block_frames =
      std::clamp<hsize_t>(kMaxChunkBytes / (frame_values * sizeof(double)), 1, kChunkFrames);
  m.pending_pose.reserve(7 * m.nbody * m.block_frames);
  m.pending_node.reserve(3 * m.nnode * m.block_frames);
  m.pending_time.reserve(m.block_frames);
  SilenceHdf5();
  m.file = File(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, FileAccess().get()));
  if (!m.file.ok()) {
    m.error = "cannot create " + path + Hdf5Detail();
    return m.error;
  }
  try {
    WriteStringAttr(m.file.get(), "format", kFormatName);
    WriteIntAttr(m.file.get(), "version", kFormatVersion);
    WriteStringAttr(m.file.get(), "deck", deck);
    WriteStringAttr(m.file.get(), "title", title);
    WriteGeometry(m.file.get(), geometry);
    Hid frames = MakeGroup(m.file.get(), "frames");
    m.time = MakeFrameDataset(frames.get(), "time", {});
    m.body_pose = MakeFrameDataset(frames.get(), "body_pose", {m.nbody, 7});
    m.node_position = MakeFrameDataset(frames.get(), "node_position", {m.nnode, 3});
    Check(H5Fflush(m.file.get(), H5F_SCOPE_LOCAL), "cannot flush", path);
  } catch (const Failure& f) {
    m.error = "cannot write " + path + ": " + f.message;
    m.time.Reset();
    m.body_pose.Reset();
    m.node_position.Reset();
    m.file.Reset();
    H5Eclear2(H5E_DEFAULT);
  }
  return m.error;
}

std::string KinematicsWriter::Append(double time, std::span<const KinematicsPose> X_WB,
                                     std::span<const std::array<double, 3>> p_WN) {
  if (!is_open()) throw std::logic_error("KinematicsWriter::Append: the writer is not open");
  Impl& m = *impl_;
  if (X_WB.size() != m.nbody || p_WN.size() != m.nnode) {
    throw std::invalid_argument("KinematicsWriter::Append: " + std::to_string(X_WB.size()) +
                                " poses and " + std::to_string(p_WN.size()) + " nodes for " +
                                std::to_string(m.nbody) + " bodies and " + std::to_string(m.nnode) +
                                " nodes of " + m.path);
  }
  if (!std::isfinite(time) || (m.frames > 0 && !(time > m.last_time))) {
    throw std::invalid_argument("KinematicsWriter::Append: time " + std::to_string(time) + " in " +
                                m.path + " is not finite or not after the previous frame's");
  }
  if (!m.error.empty()) return m.error;
  // Into the pending block (room reserved by Open); written when the block is full.
  const double* pose = reinterpret_cast<const double*>(X_WB.data());
  const double* node = reinterpret_cast<const double*>(p_WN.data());
  m.pending_pose.insert(m.pending_pose.end(), pose, pose + 7 * m.nbody);
  m.pending_node.insert(m.pending_node.end(), node, node + 3 * m.nnode);
  m.pending_time.push_back(time);
  ++m.frames;
  m.last_time = time;
  return m.frames - m.written >= m.block_frames ? m.WritePending() : "";
}

std::string KinematicsWriter::Flush() {
  if (!is_open()) throw std::logic_error("KinematicsWriter::Flush: the writer is not open");
  Impl& m = *impl_;
  if (!m.WritePending().empty()) return m.error;
  try {
    Check(H5Fflush(m.file.get(), H5F_SCOPE_LOCAL), "cannot flush", m.path);
  } catch (const Failure& f) {
    m.error = "cannot write " + m.path + ": " + f.message;
  }
  return m.error;
}

std::string KinematicsWriter::Close() {
  if (!impl_) return "";
  Impl& m = *impl_;
  if (m.file.ok()) {
    m.WritePending();
    m.time.Reset();
    m.body_pose.Reset();
    m.node_position.Reset();
    const hid_t id = m.file.get();
    const herr_t status = H5Fclose(id);
    m.file = Hid();
    if (status < 0 && m.error.empty()) m.error = "cannot close " + m.path + Hdf5Detail();
  }
  return m.error;
}

// ---------------------------------------------------------------- reading

ReadResult<KinematicsFile> ReadKinematicsFile(const std::string& path) {
  ReadResult<KinematicsFile> result;
  auto fail = [&](std::string message) {
    result.AddError({path, 0}, std::move(message));
    return result;
  };
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return fail("cannot open: no such file");
  if (std::filesystem::is_directory(path, ec)) return fail("cannot open: it is a directory");
  SilenceHdf5();
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    return fail("not an HDF5 file (a kinematics file is HDF5, see docs/file-formats.md)");
  }
  try {
    Hid fapl = FileAccess();
    Hid file =
        File(Check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), "cannot open the HDF5 file"));
    result.value = Reader(file.get()).Read();
  } catch (const Failure& f) {
    H5Eclear2(H5E_DEFAULT);
    result.value.reset();
    return fail(f.message);
  } catch (const std::bad_alloc&) {
    H5Eclear2(H5E_DEFAULT);
    result.value.reset();
    return fail("the sizes in the file are too large to read (corrupt file?)");
  } catch (const std::length_error&) {
    H5Eclear2(H5E_DEFAULT);
    result.value.reset();
    return fail("the sizes in the file are too large to read (corrupt file?)");
  }
  return result;
}

}  // namespace manikin
