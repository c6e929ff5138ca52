// Rendering through OSMesa: a fixed tiny scene (one ellipsoid on a plane, side camera)
// against a stored PNG within a pixel tolerance, and the frames, manifest and ordered
// frames of RenderFrames. MANIKIN_UPDATE_GOLDEN=1 rewrites the stored image (after a
// deliberate change to the drawing; look at it before committing).

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "manikin/render/render.h"

namespace manikin::render {
namespace {

const std::string kGolden =
    std::string(MANIKIN_SOURCE_DIR) + "/tests/data/render/ellipsoid_on_plane.png";

KinematicsFile EllipsoidOnPlane(int frames = 1) {
  KinematicsFile f;
  f.title = "golden";
  f.geometry.bodies = {{"/Ball/Ball_bod", "Ball"}};
  f.geometry.ellipsoids = {{"/Ball/Ball_ell", 0, {}, {0.3, 0.2, 0.25}, 2}};
  f.geometry.planes = {{"/Floor_pln", -1, {{{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}}}}};
  for (int k = 0; k < frames; ++k) {
    KinematicsFrame fr;
    fr.time = 0.01 * k;
    fr.X_WB = {{{0.05 * k, 0, 0.25}, {1, 0, 0, 0}}};
    f.frames.push_back(fr);
  }
  return f;
}

RenderOptions Small() {
  RenderOptions o;
  o.width = 160;
  o.height = 120;
  o.grid = true;
  o.title = "";
  return o;
}

TEST(GoldenTest, EllipsoidOnPlaneMatchesTheStoredImage) {
  const std::vector<std::uint8_t> rgb = RenderFrameRgb(EllipsoidOnPlane(), 0, Small());
  ASSERT_EQ(rgb.size(), 160u * 120u * 3u);
  if (std::getenv("MANIKIN_UPDATE_GOLDEN")) {
    ASSERT_EQ(WritePng(kGolden, rgb, 160, 120, 9), "");
    GTEST_SKIP() << "rewrote " << kGolden;
  }
  int w = 0, h = 0;
  const std::vector<std::uint8_t> golden = ReadPngRgb(kGolden, &w, &h);
  ASSERT_EQ(w, 160);
  ASSERT_EQ(h, 120);
  // Software rasterisers differ in the last bits between versions: allow small colour
  // differences everywhere and larger ones on 1 % of the pixels (edges).
  int far = 0;
  double sum = 0;
  for (size_t i = 0; i < rgb.size(); i += 3) {
    int d = 0;
    for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(rgb[i + k]) - int(golden[i + k])));
    sum += d;
    far += d > 24;
  }
  EXPECT_LE(far, 160 * 120 / 100) << "pixels far from the stored image";
  EXPECT_LE(sum / (160.0 * 120.0), 2.0) << "mean difference";
  // The picture is not blank: the ball's colour is in the middle, the background at a corner.
  const size_t centre = (60 * 160 + 80) * 3, corner = (118 * 160 + 2) * 3;
  EXPECT_NE(rgb[centre], rgb[corner]);
}

// A belt (a node set without triangles) across the ball is drawn: the frame differs from
// the one without it along a line of pixels.
TEST(GoldenTest, BeltIsDrawnAsALine) {
  KinematicsFile f = EllipsoidOnPlane();
  const std::vector<std::uint8_t> without = RenderFrameRgb(f, 0, Small());
  f.geometry.node_sets = {{"/Belt/Lap_blt", 2, {}}};
  f.frames[0].p_WN = {{-0.3, -0.3, 0.25}, {0.3, -0.3, 0.45}};
  const std::vector<std::uint8_t> with = RenderFrameRgb(f, 0, Small());
  int changed = 0;
  for (size_t i = 0; i < with.size(); i += 3) changed += with[i] != without[i];
  EXPECT_GT(changed, 60);
  EXPECT_LT(changed, 160 * 120 / 10);
}

TEST(GoldenTest, RenderFramesWritesFramesManifestAndOrderedPixels) {
  namespace fs = std::filesystem;
  // A folder of its own: the suite runs in several checkouts at once on one machine.
  const std::string dir =
      ::testing::TempDir() + "/manikin_render_frames_" + std::to_string(::getpid());
  fs::remove_all(dir);
  const KinematicsFile f = EllipsoidOnPlane(6);
  RenderOptions o = Small();
  o.jobs = 2;
  o.views = {ViewSpec{View::kSide, ""}, ViewSpec{View::kFront, ""}};
  std::vector<std::vector<std::uint8_t>> seen;
  const RenderResult r = RenderFrames(f, SelectFrames(f, {}, {}, 1, {}), o, dir, {},
                                      [&](const std::vector<std::uint8_t>& rgb, int, int) {
                                        seen.push_back(rgb);
                                        return true;
                                      });
  ASSERT_EQ(r.files.size(), 6u);
  ASSERT_EQ(seen.size(), 6u);
  for (size_t k = 0; k < 6; ++k) {
    int w = 0, h = 0;
    const std::vector<std::uint8_t> png = ReadPngRgb(dir + "/" + r.files[k], &w, &h);
    EXPECT_EQ(png, seen[k]) << "frame " << k << " out of order";
  }
  std::ifstream m(dir + "/manifest.csv");
  std::string line;
  std::getline(m, line);
  EXPECT_EQ(line, "# manikin frames 1");
  std::getline(m, line);
  std::getline(m, line);
  EXPECT_EQ(line, "index,time,file");
  std::getline(m, line);
  EXPECT_EQ(line, "0,0,frame_00000.png");
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos);
  // An encoder that stops taking frames (ffmpeg died) does not stall the render: the rest
  // of the frames are still written.
  int taken = 0;
  fs::remove_all(dir);
  const RenderResult r2 =
      RenderFrames(f, SelectFrames(f, {}, {}, 1, {}), o, dir, {},
                   [&](const std::vector<std::uint8_t>&, int, int) { return ++taken < 2; });
  EXPECT_EQ(taken, 2);
  EXPECT_EQ(r2.files.size(), 6u);
  EXPECT_TRUE(fs::exists(dir + "/frame_00005.png"));
  // A shorter render into the same directory leaves none of the older frames behind.
  RenderFrames(f, SelectFrames(f, {}, {}, 2, {}), o, dir);
  EXPECT_TRUE(fs::exists(dir + "/frame_00002.png"));
  EXPECT_FALSE(fs::exists(dir + "/frame_00003.png"));
}

}  // namespace
}  // namespace manikin::render
