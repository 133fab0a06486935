// [render] frames = true (docs/rendering.md "Frames during a run"): `ibdem
// run` renders every VTK frame it writes on a background thread, and every
// frame is a PNG when the command exits, also when the run is interrupted.
#include <catch2/catch.hpp>

#include "render_images.hpp"

using namespace render_test;

namespace {

// render_scene.toml with [render] frames = true, in ROOT.
fs::path scene_with_frames(const fs::path& root) {
  fs::remove_all(root);
  fs::create_directories(root);
  const fs::path scene = root / "scene.toml";
  std::ofstream(scene) << slurp(std::string(IBDEM_TEST_DATA) + "/regression/render_scene.toml")
                       << "\n[render]\nframes = true\ncolor_by = \"material\"\n";
  return scene;
}

std::size_t count_files(const fs::path& dir, const std::string& prefix) {
  std::size_t n = 0;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().rfind(prefix, 0) == 0;
  return n;
}

}  // namespace

TEST_CASE("run with [render] frames = true: a PNG of every frame when the run ends", "[unit][render]") {
  const fs::path scene = scene_with_frames("render_during_run");
  REQUIRE(run("run " + scene.string() + " --out render_during_run/run --threads 1 --quiet",
              "render_during_run/log.txt") == 0);
  const std::string log = slurp("render_during_run/log.txt");
  INFO(log);
  for (const char* f : {"frame_000000.png", "frame_000001.png", "frame_000002.png"}) {
    INFO(f);
    REQUIRE(fs::exists(fs::path("render_during_run/run/renders") / f));
  }
  CHECK(log.find("rendered 3 frame(s)") != std::string::npos);
  CHECK(slurp("render_during_run/run/report.json").find("renders no frames") == std::string::npos);
  // The frames follow the scene's [render] table: coloured by material.
  const Pixels p = read_png("render_during_run/run/renders/frame_000002.png");
  CHECK(p.width == 1280);
  CHECK(p.height == 720);
  CHECK(count(p, [](int r, int g, int b) { return std::abs(r - 77) <= 3 && std::abs(g - 204) <= 3 && std::abs(b - 77) <= 3; }) >
        5000);
}

TEST_CASE("[render] frames = true without VTK frames says so", "[unit][render]") {
  const fs::path scene = scene_with_frames("render_no_frames");
  std::string text = slurp(scene);
  text.replace(text.find("interval = 1e-3"), 15, "interval = 0.0");
  std::ofstream(scene) << text;
  REQUIRE(run("run " + scene.string() + " --out render_no_frames/run --threads 1 --quiet", "render_no_frames/log.txt") ==
          0);
  CHECK(slurp("render_no_frames/log.txt").find("wrote no VTK frame to render") != std::string::npos);
  CHECK_FALSE(fs::exists("render_no_frames/run/renders/frame_000000.png"));
}

TEST_CASE("an interrupted run still renders every frame it wrote", "[unit][render]") {
  const fs::path scene = scene_with_frames("render_interrupted");
  // SIGINT after 3 s of a run that would take about 20 s (60 frames).
  const std::string cmd = "cd render_interrupted && timeout --preserve-status -s INT 3 env -u DISPLAY " +
                          std::string(IBDEM_BINARY) + " run scene.toml --out run --end-time 0.06 --threads 1 --quiet"
                          " > log.txt 2>&1";
  const int s = std::system(cmd.c_str());
  const std::string log = slurp("render_interrupted/log.txt");
  INFO(log);
  REQUIRE(WIFEXITED(s));
  CHECK(WEXITSTATUS(s) == 130);
  const std::size_t written = count_files("render_interrupted/run/frames", "particles_");
  CHECK(written >= 2);
  CHECK(written < 61);
  CHECK(count_files("render_interrupted/run/renders", "frame_") == written);
}
