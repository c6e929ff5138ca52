// manikin-render: off-screen PNG frames (and a video) of a run's kinematics
// (docs/tools/manikin-render.md).

#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "manikin/core/kinematics_file.h"
#include "manikin/render/render.h"

namespace {

using namespace manikin;
using namespace manikin::render;

constexpr const char* kUsage = R"(usage: manikin-render RUN_DIR|FILE.kin.h5 -o FRAMES_DIR [options]

Draws the bodies' surfaces of a run's kinematics file into PNG frames, off-screen, on
every core, with the simulated time burnt into each frame and a manifest
(FRAMES_DIR/manifest.csv: index, time, file).

  -o DIR                 directory of the frames (created; required)
  --camera VIEW          front | side | top | iso | follow:BODY (default side)
  --views V1,V2,...      several views side by side in each frame (same choices)
  --size WxH             frame size in pixels (default 1280x720)
  --from T, --to T       simulated time range [s] (default: the whole run)
  --every N              every N-th frame of the file (default 1)
  --fps F                one frame per 1/F s of simulated time instead
  --colour system|body|surface|group   colouring (default system; group: the deck's
                         GROUP_MB contact groups, a surface in its first group's colour)
  --wireframe            edges over the shaded surfaces
  --grid                 a ground grid on z = 0
  --title TEXT           burnt in before the time (default: the run's name; "" for none)
  --mesh FILE[@BODY]     an environment mesh (OBJ, STL, glTF, PLY, ...) in the reference
                         space or fixed to a body (repeatable)
  --mesh-unit m|mm       unit of the mesh files' coordinates (default m)
  --video FILE.mp4       also encode the frames with ffmpeg (when it is installed)
  --video-rate R         frames per second of the video (default 30)
  --jobs N               worker threads (default 2)
  --quiet                no progress
  -h, --help             show this help

Exit status: 0 the frames (and the video) were written; 1 the file could not be read, the
range or a body does not exist, or writing failed (no frames are left behind); 2 bad
command line.
)";

bool ParseSize(const std::string& s, int* w, int* h) {
  const size_t x = s.find('x');
  if (x == std::string::npos) return false;
  char* end = nullptr;
  const long a = std::strtol(s.c_str(), &end, 10);
  if (end != s.c_str() + x) return false;
  const long b = std::strtol(s.c_str() + x + 1, &end, 10);
  if (*end != '\0' || a < 16 || b < 16 || a > 8192 || b > 8192) return false;
  *w = static_cast<int>(a), *h = static_cast<int>(b);
  return true;
}

ViewSpec ParseViewSpec(const std::string& s) {
  ViewSpec v;
  if (s.rfind("follow:", 0) == 0) {
    v.follow_body = s.substr(7);
    if (v.follow_body.empty()) throw std::invalid_argument("follow: needs a body name");
    return v;
  }
  v.view = ParseView(s);
  return v;
}

bool HaveFfmpeg() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

}  // namespace

int main(int argc, char** argv) {
  const std::string tool = "manikin-render";
  std::string input, out_dir, video, title;
  bool title_given = false, quiet = false;
  std::optional<double> from, to, fps;
  int every = 1;
  double video_rate = 30;
  float mesh_scale = 1.0f;
  RenderOptions o;
  std::string camera, views, size, colour, mesh_unit;
  std::optional<double> every_n, jobs, rate;
  std::vector<std::string> meshes;
  cli::ArgParser args(tool, kUsage);
  args.Value("-o", "a directory", &out_dir)
      .Value("--camera", "a view", &camera)
      .Value("--views", "a list of views", &views)
      .Value("--size", "WxH", &size)
      .Number("--from", "a time [s]", &from)
      .Number("--to", "a time [s]", &to)
      .Number("--every", "a whole number >= 1", &every_n)
      .Number("--fps", "a number > 0", &fps)
      .Value("--colour,--color", "system, body, surface or group", &colour)
      .Flag("--wireframe", &o.wireframe)
      .Flag("--grid", &o.grid)
      .Value("--title", "a text", &title)
      .Repeated("--mesh", "a file", &meshes)
      .Value("--mesh-unit", "m or mm", &mesh_unit)
      .Value("--video", "a file name", &video)
      .Number("--video-rate", "a number > 0", &rate)
      .Number("--jobs", "a whole number >= 1", &jobs)
      .Flag("-q,--quiet", &quiet)
      .Positional("the run directory or kinematics file", &input);
  if (const std::optional<int> rc = args.Parse(argc, argv)) return *rc;
  title_given = args.Given("--title");
  try {
    if (!camera.empty() && !views.empty())
      return cli::UsageError(tool, "--camera and --views both given; use one");
    if (args.Given("--camera") || args.Given("--views")) {
      const std::string& list_text = camera.empty() ? views : camera;
      o.views.clear();
      std::stringstream list(list_text);
      for (std::string item; std::getline(list, item, ',');) o.views.push_back(ParseViewSpec(item));
      if (o.views.empty())
        return cli::UsageError(
            tool, std::string(camera.empty() ? "--views" : "--camera") + " needs a view");
      if (!camera.empty() && o.views.size() != 1)
        return cli::UsageError(tool, "--camera takes one view; use --views");
    }
  } catch (const std::invalid_argument& e) {
    return cli::UsageError(tool, e.what());
  }
  if (args.Given("--size") && !ParseSize(size, &o.width, &o.height)) {
    return cli::UsageError(tool, "--size '" + size + "' is not WxH with 16..8192 each");
  }
  for (const auto& [option, value] : {std::pair{"--fps", fps}, std::pair{"--video-rate", rate}}) {
    if (value && !(*value > 0))
      return cli::UsageError(tool, std::string(option) + " needs a number > 0");
  }
  for (const auto& [option, value] : {std::pair{"--every", every_n}, std::pair{"--jobs", jobs}}) {
    if (value && (*value < 1 || *value != std::floor(*value) || *value > 1e6)) {
      return cli::UsageError(tool, std::string(option) + " needs a whole number >= 1");
    }
  }
  if (every_n) every = static_cast<int>(*every_n);
  if (jobs) o.jobs = static_cast<int>(*jobs);
  if (rate) video_rate = *rate;
  if (colour == "system")
    o.colour_by = ColourBy::kSystem;
  else if (colour == "body")
    o.colour_by = ColourBy::kBody;
  else if (colour == "surface")
    o.colour_by = ColourBy::kSurface;
  else if (colour == "group")
    o.colour_by = ColourBy::kGroup;
  else if (args.Given("--colour"))
    return cli::UsageError(tool, "--colour '" + colour + "': use system, body, surface or group");
  if (args.Given("--video") && video.empty())
    return cli::UsageError(tool, "--video needs a file name");
  if (video.find('\'') != std::string::npos)
    return cli::UsageError(tool, "--video: a file name without quotes, please");
  for (const std::string& spec : meshes) {
    if (spec.empty()) return cli::UsageError(tool, "--mesh needs a file");
    const size_t at = spec.rfind('@');
    o.meshes.push_back(
        {spec.substr(0, at), at == std::string::npos ? "" : spec.substr(at + 1), 1.0f});
  }
  if (args.Given("--mesh-unit") && mesh_unit != "m" && mesh_unit != "mm") {
    return cli::UsageError(tool, "--mesh-unit '" + mesh_unit + "': use m or mm");
  }
  if (mesh_unit == "mm") mesh_scale = 0.001f;
  if (input.empty()) return cli::UsageError(tool, "no run directory or kinematics file given");
  if (out_dir.empty()) return cli::UsageError(tool, "no frames directory given (-o DIR)");

  // A run directory holds one <run>.kin.h5.
  namespace fs = std::filesystem;
  std::string path = input;
  if (fs::is_directory(input)) {
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(input)) {
      const std::string n = e.path().filename().string();
      if (n.size() > 7 && n.compare(n.size() - 7, 7, ".kin.h5") == 0)
        found.push_back(e.path().string());
    }
    if (found.size() != 1) {
      std::cerr << tool << ": " << input << ": "
                << (found.empty() ? "no" : std::to_string(found.size()))
                << " kinematics files (*.kin.h5) in the directory; give the file\n";
      return cli::kExitFailed;
    }
    path = found[0];
  }
  const ReadResult<KinematicsFile> file = ReadKinematicsFile(path);
  if (!file.ok()) {
    std::cerr << tool << ": " << file.error() << "\n";
    return cli::kExitFailed;
  }
  for (const std::string& w : file.warnings()) std::cerr << w << "\n";
  o.title = title_given ? title : file.value->title;
  for (RenderOptions::MeshFile& m : o.meshes) m.scale = mesh_scale;
  FILE* encoder = nullptr;
  try {
    const std::vector<size_t> frames = SelectFrames(*file.value, from, to, every, fps);
    for (const ViewSpec& v : o.views) {
      if (!v.follow_body.empty()) FindBody(file.value->geometry, v.follow_body);
    }
    std::function<bool(const std::vector<std::uint8_t>&, int, int)> sink;
    const bool encode = !video.empty() && HaveFfmpeg();
    if (!video.empty()) {
      if (!encode) {
        std::cerr << tool << ": ffmpeg is not installed: writing the frames only, no video ("
                  << video << ")\n";
      } else {
        std::ostringstream cmd;
        cmd << "ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " << o.width << "x"
            << o.height << " -r " << video_rate
            << " -i - -c:v libx264 -pix_fmt yuv420p -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' '" << video
            << "'";
        // An encoder that dies must not kill us with SIGPIPE: the write fails instead.
        std::signal(SIGPIPE, SIG_IGN);
        encoder = popen(cmd.str().c_str(), "w");
        if (!encoder) throw std::runtime_error("cannot start ffmpeg");
        sink = [&](const std::vector<std::uint8_t>& rgb, int, int) {
          return std::fwrite(rgb.data(), 1, rgb.size(), encoder) == rgb.size();
        };
      }
    }
    const bool tty = !quiet && isatty(STDERR_FILENO);
    auto progress = [&](int done, int total) {
      if (quiet) return;
      if (tty) {
        const int width = 30, filled = width * done / total;
        std::cerr << "\r[" << std::string(filled, '#') << std::string(width - filled, '.') << "] "
                  << done << "/" << total << " frames" << std::flush;
      } else if (done == total || done % std::max(1, total / 10) == 0) {
        std::cerr << tool << ": " << done << "/" << total << " frames\n";
      }
    };
    const RenderResult r = RenderFrames(*file.value, frames, o, out_dir, progress, sink);
    if (tty) std::cerr << "\n";
    if (encoder) {
      const int status = pclose(encoder);
      encoder = nullptr;
      if (status != 0) {
        std::cerr << tool << ": ffmpeg failed (status " << status << "); the frames are in "
                  << out_dir << "\n";
        return cli::kExitFailed;
      }
    }
    char rate[64];
    std::snprintf(rate, sizeof rate, "%.1f",
                  r.wall_seconds > 0 ? r.files.size() / r.wall_seconds : 0.0);
    std::cout << tool << ": " << r.files.size() << " frames of " << o.width << "x" << o.height
              << " in " << out_dir << "/ (manifest.csv), " << rate << " frames/s"
              << (encode ? ", video " + video : "") << "\n";
  } catch (const std::exception& e) {
    if (encoder) pclose(encoder);
    if (!video.empty()) {
      std::error_code ec;
      fs::remove(video, ec);
    }
    std::cerr << tool << ": " << path << ": " << e.what() << "\n";
    return cli::kExitFailed;
  }
  return cli::kExitOk;
}
