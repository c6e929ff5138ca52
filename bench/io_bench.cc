// Cost of appending one output frame to the run output files (docs/file-formats.md): a
// kinematics frame of a 60-body model (with and without 2000 facet nodes), a time-history
// row of 100 columns, a JNTPOS frame of 60 joints. Every kinematics and JNTPOS append
// includes the flush that lets a run that stops early leave a readable file (a run
// flushes its kinematics file once a second); time-history rows go into the writer's
// buffer (also flushed by the run once a second).

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "manikin/core/jntpos.h"
#include "manikin/core/kinematics_file.h"
#include "manikin/core/time_history.h"

namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("manikin_bench_io_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// Frames per benchmark run: a 0.2 s run with output every 0.1 ms.
constexpr int kFrames = 2000;

void BM_KinematicsAppend(benchmark::State& state) {
  const int nbody = static_cast<int>(state.range(0)), nnode = static_cast<int>(state.range(1));
  manikin::KinematicsGeometry g;
  for (int b = 0; b < nbody; ++b) {
    g.bodies.push_back({"/Ped/B" + std::to_string(b) + "_bod", "Ped"});
    g.ellipsoids.push_back({"/Ped/E" + std::to_string(b) + "_ell", b, {}, {0.05, 0.05, 0.1}, 2});
  }
  if (nnode > 0) g.node_sets.push_back({"/Car/Seat_fac", nnode, {}});
  std::vector<manikin::KinematicsPose> poses(static_cast<size_t>(nbody));
  std::vector<std::array<double, 3>> nodes(static_cast<size_t>(nnode), {0.1, 0.2, 0.3});
  const std::string path = TempPath("kinematics.h5");
  manikin::KinematicsWriter w;
  if (!w.Open(path, "bench.xml", "bench", g).empty()) state.SkipWithError("cannot open");
  double t = 0;
  for (auto _ : state) {
    for (auto& p : poses) p.p[0] = t;
    benchmark::DoNotOptimize(w.Append(t, poses, nodes));
    benchmark::DoNotOptimize(w.Flush());
    t += 1e-4;
  }
  w.Close();
  state.counters["bytes/frame"] = static_cast<double>(std::filesystem::file_size(path)) /
                                  static_cast<double>(state.iterations());
  std::filesystem::remove(path);
}
BENCHMARK(BM_KinematicsAppend)
    ->Args({60, 0})
    ->Args({60, 2000})
    ->Iterations(kFrames)
    ->Unit(benchmark::kMicrosecond);

void BM_TimeHistoryAppend(benchmark::State& state) {
  const size_t ncol = static_cast<size_t>(state.range(0));
  std::vector<manikin::TimeHistoryColumn> columns(ncol, {"/Ped/Head_bod", "X", "m/s^2", "NONE"});
  std::vector<double> row(ncol, 0.0);
  const std::string path = TempPath("th.csv");
  manikin::TimeHistoryWriter w;
  if (!w.Open(path, columns).empty()) state.SkipWithError("cannot open");
  double t = 0;
  for (auto _ : state) {
    for (size_t c = 0; c < ncol; ++c) row[c] = t * static_cast<double>(c) + 0.1;
    benchmark::DoNotOptimize(w.Append(t, row));
    t += 1e-4;
  }
  w.Close();
  std::filesystem::remove(path);
}
BENCHMARK(BM_TimeHistoryAppend)->Arg(100)->Iterations(kFrames)->Unit(benchmark::kMicrosecond);

void BM_JntposAppend(benchmark::State& state) {
  manikin::JntposFrame frame;
  for (int j = 0; j < state.range(0); ++j) {
    frame.joints.push_back({"/Ped/J" + std::to_string(j) + "_jnt",
                            "JOINT.SPHE",
                            {{"R1", 0.1 * j}, {"R2", 0.2}, {"R3", 1.0 / 3.0}}});
  }
  const std::string path = TempPath("run.jntpos");
  manikin::JntposWriter w;
  if (!w.Open(path).empty()) state.SkipWithError("cannot open");
  for (auto _ : state) {
    benchmark::DoNotOptimize(w.Append(frame));
    frame.time += 1e-4;
  }
  w.Close();
  std::filesystem::remove(path);
}
BENCHMARK(BM_JntposAppend)->Arg(60)->Iterations(kFrames)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
