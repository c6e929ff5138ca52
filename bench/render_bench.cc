// Issue 6's figure: rendering the pedestrian impact e_ped50el at 1280x720, side view, PNG
// files included, on both cores (RenderFrames as manikin-render runs it). Goal: >= 20
// frames per second. The run is simulated once first to get its kinematics file.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <optional>
#include <sstream>

#include "manikin/core/diagnostics.h"
#include "manikin/core/kinematics_file.h"
#include "manikin/render/render.h"
#include "manikin/sim/compile.h"
#include "manikin/sim/run.h"

namespace {

using namespace manikin;

const KinematicsFile* PedestrianKinematics() {
  static const std::optional<KinematicsFile> file = []() -> std::optional<KinematicsFile> {
    Diagnostics diag;
    const std::optional<sim::Model> m =
        sim::CompileDeckFile(std::string(MANIKIN_SOURCE_DIR) + "/models/e_ped50el.xml", {}, diag);
    if (!m) return std::nullopt;
    sim::RunOptions opt;
    opt.run_dir = std::filesystem::temp_directory_path() / "manikin_bench_render_run";
    std::ostringstream log;
    if (!sim::RunSimulation(*m, opt, log).completed) return std::nullopt;
    ReadResult<KinematicsFile> k = ReadKinematicsFile(opt.run_dir + "/e_ped50el.kin.h5");
    std::filesystem::remove_all(opt.run_dir);
    return k.ok() ? std::optional<KinematicsFile>(std::move(*k.value)) : std::nullopt;
  }();
  return file ? &*file : nullptr;
}

// The kinematics, or the benchmark skipped with the reason.
const KinematicsFile* FileOrSkip(benchmark::State& st) {
  const KinematicsFile* file = PedestrianKinematics();
  if (!file) st.SkipWithError("the e_ped50el run failed");
  return file;
}

void BM_RenderPedestrianSide(benchmark::State& st) {
  const KinematicsFile* file = FileOrSkip(st);
  if (!file) return;
  render::RenderOptions o;
  o.width = 1280;
  o.height = 720;
  o.jobs = static_cast<int>(st.range(0));
  const std::vector<size_t> frames = render::SelectFrames(*file, {}, {}, 1, {});
  const std::string dir = std::filesystem::temp_directory_path() / "manikin_bench_render_frames";
  double wall = 0;
  for (auto _ : st) wall += render::RenderFrames(*file, frames, o, dir).wall_seconds;
  std::filesystem::remove_all(dir);
  const double n = static_cast<double>(st.iterations());
  st.counters["frames"] = static_cast<double>(frames.size());
  st.counters["frames_per_s"] = frames.size() * n / wall;
}
BENCHMARK(BM_RenderPedestrianSide)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(2);

// One frame's parts: posing the scene and drawing it (no PNG), 1280x720.
void BM_RenderOneFrame(benchmark::State& st) {
  const KinematicsFile* file = FileOrSkip(st);
  if (!file) return;
  render::RenderOptions o;
  for (auto _ : st)
    benchmark::DoNotOptimize(render::RenderFrameRgb(*file, file->frames.size() / 2, o));
}
BENCHMARK(BM_RenderOneFrame)->Unit(benchmark::kMillisecond)->Iterations(5);

// Writing one 1280x720 frame as PNG at zlib levels 1 and 6 (the default).
void BM_WritePng(benchmark::State& st) {
  const KinematicsFile* file = FileOrSkip(st);
  if (!file) return;
  render::RenderOptions o;
  const std::vector<std::uint8_t> rgb = render::RenderFrameRgb(*file, file->frames.size() / 2, o);
  const std::string path = std::filesystem::temp_directory_path() / "manikin_bench.png";
  for (auto _ : st) render::WritePng(path, rgb, o.width, o.height, static_cast<int>(st.range(0)));
  st.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}
BENCHMARK(BM_WritePng)->Arg(1)->Arg(6)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
