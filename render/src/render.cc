// Frame selection, cameras, the worker threads and the manifest (render.h).

#include "manikin/render/render.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "gl_draw.h"
#include "manikin/core/deck_writer.h"
#include "manikin/core/output_file.h"

namespace manikin::render {

namespace {

Eigen::Vector3f Position(const KinematicsPose& p) {
  return Eigen::Vector3d(p.p[0], p.p[1], p.p[2]).cast<float>();
}

// The cameras of every view for every selected frame: fixed views fitted once to the
// bounds of all selected frames (so the picture does not jitter), followed views fitted to
// the followed system's extent around the body and moved with it.
struct CameraPlan {
  std::vector<std::vector<Camera>> per_frame;  // [position in frames][view]
  Eigen::AlignedBox3f bounds;                  // of all selected frames (the ground grid)
};

CameraPlan PlanCameras(const KinematicsFile& file, const SceneGeometry& g,
                       const std::vector<size_t>& frames, const RenderOptions& o) {
  CameraPlan plan;
  const int nviews = static_cast<int>(o.views.size());
  const float aspect =
      static_cast<float>(o.width) / static_cast<float>(nviews) / static_cast<float>(o.height);
  std::vector<int> follow(nviews, -1);
  for (int v = 0; v < nviews; ++v) {
    if (!o.views[v].follow_body.empty())
      follow[v] = FindBody(file.geometry, o.views[v].follow_body);
  }
  std::map<int, Eigen::AlignedBox3f> relative;  // followed body -> its system's extent around it
  Eigen::AlignedBox3f moving;                   // of the surfaces on bodies
  for (size_t f : frames) {
    const Scene s = PoseScene(g, file.frames[f]);
    plan.bounds.extend(s.bounds);
    moving.extend(s.moving_bounds);
    for (int body : follow) {
      if (body < 0) continue;
      const Eigen::Vector3f origin = Position(file.frames[f].X_WB[body]);
      const std::string& system = file.geometry.bodies[body].system;
      for (const PlacedItem& p : s.placed) {
        const SceneItem& it = g.items[p.item];
        if (it.body < 0 || file.geometry.bodies[it.body].system != system) continue;
        relative[body].extend(
            Eigen::AlignedBox3f(p.bounds.min() - origin, p.bounds.max() - origin));
      }
    }
  }
  // The cameras frame what moves: a road or floor plane of the environment would otherwise
  // shrink the models to a few pixels. The grid covers the same region.
  if (!moving.isEmpty()) plan.bounds = moving;
  std::vector<Camera> fixed(nviews);
  for (int v = 0; v < nviews; ++v) {
    fixed[v] = follow[v] < 0 ? FitCamera(o.views[v].view, plan.bounds, aspect)
                             : FitCamera(View::kSide, relative[follow[v]], aspect);
  }
  for (size_t f : frames) {
    std::vector<Camera> cams = fixed;
    for (int v = 0; v < nviews; ++v) {
      if (follow[v] < 0) continue;
      const Eigen::Vector3f origin = Position(file.frames[f].X_WB[follow[v]]);
      cams[v].eye += origin;
      cams[v].target += origin;
    }
    plan.per_frame.push_back(std::move(cams));
  }
  return plan;
}

std::string Stamp(const std::string& title, double time) {
  char t[64];
  std::snprintf(t, sizeof t, "t = %.1f ms", 1e3 * time);
  return title.empty() ? std::string(t) : title + "   " + t;
}

// The RGB frame from the drawer's RGBA pixels, with the time stamp burnt in.
std::vector<std::uint8_t> Finish(const std::uint8_t* rgba, const RenderOptions& o, double time) {
  const size_t n = static_cast<size_t>(o.width) * o.height;
  std::vector<std::uint8_t> rgb(3 * n);
  for (size_t i = 0; i < n; ++i) {
    rgb[3 * i] = rgba[4 * i], rgb[3 * i + 1] = rgba[4 * i + 1], rgb[3 * i + 2] = rgba[4 * i + 2];
  }
  const int scale = std::max(1, o.height / 240);
  DrawText(rgb, o.width, o.height, 4 * scale, 4 * scale, Stamp(o.title, time), scale, {30, 30, 34});
  return rgb;
}

void CheckOptions(const KinematicsFile& file, const RenderOptions& o) {
  if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192) {
    throw std::invalid_argument("image size " + std::to_string(o.width) + "x" +
                                std::to_string(o.height) + " is outside 16x16 .. 8192x8192");
  }
  if (o.views.empty()) throw std::invalid_argument("no view");
  if (file.frames.empty()) throw std::invalid_argument("the kinematics file has no frames");
}

std::string FrameName(size_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05zu.png", k);
  return name;
}

// The tessellated surfaces of the file and the environment meshes of the options.
SceneGeometry Geometry(const KinematicsFile& file, const RenderOptions& o) {
  SceneOptions so;
  so.segments = SegmentsFor(o.height);
  so.colour_by = o.colour_by;
  SceneGeometry g = BuildSceneGeometry(file.geometry, so);
  for (const RenderOptions::MeshFile& m : o.meshes) {
    const int body = m.body.empty() ? -1 : FindBody(file.geometry, m.body);
    AddMesh(g, m.path, body, ImportMesh(m.path, m.scale), Colour{0.80f, 0.80f, 0.78f});
  }
  return g;
}

}  // namespace

std::vector<size_t> SelectFrames(const KinematicsFile& file, std::optional<double> from,
                                 std::optional<double> to, int every, std::optional<double> fps) {
  if (file.frames.empty()) throw std::invalid_argument("the kinematics file has no frames");
  const double t0 = file.frames.front().time, t1 = file.frames.back().time;
  auto span = [&] {
    return " (the run's frames span " + FormatRoundTrip(t0) + " .. " + FormatRoundTrip(t1) + " s)";
  };
  const double a = from.value_or(t0), b = to.value_or(t1);
  if (from && to && *from > *to)
    throw std::invalid_argument("--from " + FormatRoundTrip(a) + " s is after --to " +
                                FormatRoundTrip(b) + " s");
  if (every < 1)
    throw std::invalid_argument("--every " + std::to_string(every) + " must be at least 1");
  if (fps && !(*fps > 0))
    throw std::invalid_argument("--fps " + FormatRoundTrip(*fps) + " must be > 0");
  const double slack = 1e-9 * std::max(1.0, std::abs(t1));
  std::vector<size_t> inside;
  for (size_t i = 0; i < file.frames.size(); ++i) {
    if (file.frames[i].time >= a - slack && file.frames[i].time <= b + slack) inside.push_back(i);
  }
  if (inside.empty()) {
    throw std::invalid_argument("no frame between " + FormatRoundTrip(a) + " and " +
                                FormatRoundTrip(b) + " s" + span());
  }
  std::vector<size_t> out;
  if (fps) {
    const double step = 1.0 / *fps;
    const double first = file.frames[inside.front()].time, last = file.frames[inside.back()].time;
    size_t k = 0;
    for (long n = 0; first + n * step <= last + slack; ++n) {
      const double t = first + n * step;
      while (k + 1 < inside.size() && std::abs(file.frames[inside[k + 1]].time - t) <=
                                          std::abs(file.frames[inside[k]].time - t))
        ++k;
      if (out.empty() || out.back() != inside[k]) out.push_back(inside[k]);
    }
  } else {
    for (size_t i = 0; i < inside.size(); i += static_cast<size_t>(every)) out.push_back(inside[i]);
  }
  return out;
}

int FindBody(const KinematicsGeometry& g, const std::string& name) {
  int found = -1, matches = 0;
  for (size_t b = 0; b < g.bodies.size(); ++b) {
    const std::string& full = g.bodies[b].name;
    if (full == name) return static_cast<int>(b);
    const std::string last = full.substr(full.find_last_of('/') + 1);
    if (last == name) found = static_cast<int>(b), ++matches;
  }
  if (matches == 1) return found;
  std::string known;
  for (size_t b = 0; b < g.bodies.size() && b < 8; ++b) known += (b ? ", " : "") + g.bodies[b].name;
  if (g.bodies.size() > 8) known += ", ... (" + std::to_string(g.bodies.size()) + " bodies)";
  if (matches > 1)
    throw std::invalid_argument("body '" + name + "' is in several systems; give its full name");
  throw std::invalid_argument("no body '" + name + "' in the kinematics file (bodies: " + known +
                              ")");
}

RenderResult RenderFrames(
    const KinematicsFile& file, const std::vector<size_t>& frames, const RenderOptions& o,
    const std::string& out_dir, const std::function<void(int, int)>& progress,
    const std::function<bool(const std::vector<std::uint8_t>&, int, int)>& ordered) {
  namespace fs = std::filesystem;
  CheckOptions(file, o);
  for (size_t f : frames) {
    if (f >= file.frames.size())
      throw std::invalid_argument("frame " + std::to_string(f) + " is not in the file");
  }
  const auto wall0 = std::chrono::steady_clock::now();
  const SceneGeometry geometry = Geometry(file, o);
  const CameraPlan plan = PlanCameras(file, geometry, frames, o);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error("cannot create " + out_dir + ": " + ec.message());

  RenderResult result;
  result.files.resize(frames.size());
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::condition_variable cv;
  std::string failure;
  int done = 0;
  std::map<size_t, std::vector<std::uint8_t>> pending;  // frames waiting for `ordered`
  size_t emitted = 0;
  bool sink_open = static_cast<bool>(ordered);
  const size_t window = 2 * static_cast<size_t>(std::max(1, o.jobs)) + 2;
  auto worker = [&] {
    try {
      GlDrawer drawer(geometry, o.width, o.height);
      const DrawStyle style{o.wireframe, o.grid};
      for (size_t k = next++; k < frames.size() && !stop; k = next++) {
        Scene scene = PoseScene(geometry, file.frames[frames[k]]);
        scene.bounds = plan.bounds;  // the grid stays put
        std::vector<std::uint8_t> rgb =
            Finish(drawer.Draw(scene, plan.per_frame[k], style), o, scene.time);
        const std::string name = FrameName(k), path = (fs::path(out_dir) / name).string(),
                          tmp = path + ".tmp";
        if (std::string err = WritePng(tmp, rgb, o.width, o.height, o.png_level); !err.empty())
          throw std::runtime_error(err);
        std::error_code rename_error;
        fs::rename(tmp, path, rename_error);
        if (rename_error)
          throw std::runtime_error("cannot write " + path + ": " + rename_error.message());
        std::unique_lock lock(mutex);
        result.files[k] = name;
        ++done;
        if (progress) progress(done, static_cast<int>(frames.size()));
        if (sink_open) {
          cv.wait(lock, [&] { return stop || !sink_open || k < emitted + window; });
          if (sink_open) pending.emplace(k, std::move(rgb));
        }
        cv.notify_all();
      }
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex);
      if (failure.empty()) failure = e.what();
      stop = true;
      cv.notify_all();
    }
  };
  std::vector<std::thread> threads;
  const int jobs = std::clamp(o.jobs, 1, std::max(1, static_cast<int>(frames.size())));
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  if (ordered) {
    // The frames to the encoder in order, as they become ready.
    std::unique_lock lock(mutex);
    // Until every frame went out, or the encoder stopped taking them (then the frames are
    // still written as PNG).
    while (emitted < frames.size() && !stop && sink_open) {
      cv.wait(lock, [&] { return stop || pending.count(emitted) > 0; });
      if (stop) break;
      std::vector<std::uint8_t> rgb = std::move(pending[emitted]);
      pending.erase(emitted);
      lock.unlock();
      const bool more = sink_open && ordered(rgb, o.width, o.height);
      lock.lock();
      if (!more) {
        sink_open = false;
        pending.clear();
      }
      ++emitted;
      cv.notify_all();
    }
  }
  for (std::thread& t : threads) t.join();
  if (!failure.empty()) {
    // No half result: the frames written so far go too.
    for (const std::string& f : result.files) {
      if (!f.empty()) fs::remove(fs::path(out_dir) / f, ec);
    }
    throw std::runtime_error(failure);
  }
  // Frames of an earlier render into the same directory that this one did not overwrite
  // would be taken for part of it: they go.
  for (const auto& e : fs::directory_iterator(out_dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.size() == 15 && n.rfind("frame_", 0) == 0 && n.compare(11, 4, ".png") == 0 &&
        std::all_of(n.begin() + 6, n.begin() + 11, [](char c) { return c >= '0' && c <= '9'; }) &&
        static_cast<size_t>(std::stoul(n.substr(6, 5))) >= frames.size()) {
      fs::remove(e.path(), ec);
    }
  }
  // The manifest: frame index, simulated time, file.
  std::ostringstream m;
  m << "# manikin frames 1\n# " << file.title << " (" << file.deck << ")\nindex,time,file\n";
  for (size_t k = 0; k < frames.size(); ++k)
    m << k << ',' << FormatRoundTrip(file.frames[frames[k]].time) << ',' << result.files[k] << '\n';
  if (std::string err = WriteFileAtomically((fs::path(out_dir) / "manifest.csv").string(), m.str());
      !err.empty()) {
    throw std::runtime_error(err);
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

std::vector<std::uint8_t> RenderFrameRgb(const KinematicsFile& file, size_t frame,
                                         const RenderOptions& o) {
  CheckOptions(file, o);
  if (frame >= file.frames.size())
    throw std::invalid_argument("frame " + std::to_string(frame) + " is not in the file");
  const SceneGeometry geometry = Geometry(file, o);
  const CameraPlan plan = PlanCameras(file, geometry, {frame}, o);
  GlDrawer drawer(geometry, o.width, o.height);
  Scene scene = PoseScene(geometry, file.frames[frame]);
  scene.bounds = plan.bounds;
  return Finish(drawer.Draw(scene, plan.per_frame[0], DrawStyle{o.wireframe, o.grid}), o,
                scene.time);
}

}  // namespace manikin::render
