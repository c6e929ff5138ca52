#pragma once
// Off-screen frames of a kinematics file (docs/tools/manikin-render.md): frame selection,
// cameras per view, drawing on every core, PNG files with a manifest, and optionally the
// raw frames in order for a video encoder. No GL, OSMesa or libpng type appears here.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "manikin/core/kinematics_file.h"
#include "manikin/render/scene.h"

namespace manikin::render {

// One view of a frame: a fixed direction, or the side view following a body.
struct ViewSpec {
  View view = View::kSide;
  std::string follow_body;  // "" or a body name (full, e.g. /Ped/Pelvis_bod, or its last part)
};

struct RenderOptions {
  int width = 1280, height = 720;  // [px] of the whole frame; views share it side by side
  std::vector<ViewSpec> views = {ViewSpec{}};
  ColourBy colour_by = ColourBy::kSystem;
  bool wireframe = false;  // edges over the shaded surfaces
  bool grid = false;       // a ground grid on z = 0
  std::string title;       // burnt in next to the time stamp ("" for none)
  int png_level = 1;       // zlib level of the PNG files (1: fastest)
  int jobs = 2;            // worker threads, one GL context each
  // Environment meshes (--mesh FILE[@BODY]): a file assimp reads, in the reference space or
  // fixed to a body, its coordinates times `scale`.
  struct MeshFile {
    std::string path;
    std::string body;  // "" for the reference space
    float scale = 1.0f;
  };
  std::vector<MeshFile> meshes;
};

// The frames of `file` from `from` to `to` [s] (each optional): every `every`-th, or, with
// `fps`, one frame per 1/fps s of simulated time (the frame nearest each point of that
// grid, each frame at most once). Throws std::invalid_argument when the range holds no
// frame of the run, naming the run's span.
std::vector<size_t> SelectFrames(const KinematicsFile& file, std::optional<double> from,
                                 std::optional<double> to, int every, std::optional<double> fps);

// The index of the body `name` names (its full name or its last path part, when that is
// unique); throws std::invalid_argument naming some of the bodies.
int FindBody(const KinematicsGeometry& geometry, const std::string& name);

struct RenderResult {
  std::vector<std::string>
      files;  // the PNG files, in frame order, relative to the output directory
  double wall_seconds = 0.0;
};

// Renders `frames` of `file` into `out_dir` as frame_NNNNN.png (N: the position in
// `frames`) and writes manifest.csv (index, time [s], file). Each PNG is written to a
// temporary name and renamed. `progress(done, total)` is called from worker threads
// (serialised). `ordered(rgb, width, height)` receives every frame's RGB pixels in frame
// order (for a video encoder); returning false stops it being called. Throws
// std::runtime_error when a GL context cannot be created or a file cannot be written.
RenderResult RenderFrames(
    const KinematicsFile& file, const std::vector<size_t>& frames, const RenderOptions& options,
    const std::string& out_dir, const std::function<void(int, int)>& progress = {},
    const std::function<bool(const std::vector<std::uint8_t>&, int, int)>& ordered = {});

// Renders one frame to RGB pixels (width * height * 3, top row first): for tests and tools.
std::vector<std::uint8_t> RenderFrameRgb(const KinematicsFile& file, size_t frame,
                                         const RenderOptions& options);

// Writes RGB pixels as a PNG with zlib `level`; "" or what failed.
std::string WritePng(const std::string& path, const std::vector<std::uint8_t>& rgb, int width,
                     int height, int level);
// Reads a PNG as RGB (tests: golden images); throws std::runtime_error naming the file.
std::vector<std::uint8_t> ReadPngRgb(const std::string& path, int* width, int* height);

// Burns `text` into RGB pixels at (x, y) [px, top-left of the text] with the 5x7 font
// scaled by `scale`, in `colour` (0..255), on a light box so it reads on any background.
void DrawText(std::vector<std::uint8_t>& rgb, int width, int height, int x, int y,
              const std::string& text, int scale, std::array<std::uint8_t, 3> colour);

}  // namespace manikin::render
