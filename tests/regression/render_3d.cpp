// 3-D frames (docs/rendering.md "3-D frames"): a pipe along x with gas,
// seen with the four camera presets; the gas section (moved with
// --section, refused outside the grid), the particles near it (or all with
// --particles all) and the pipe as a translucent surface.
#include <catch2/catch.hpp>

#include <regex>

#include "render_images.hpp"

using namespace render_test;

namespace {

const fs::path& pipe_run() {
  static const fs::path dir = [] {
    fs::remove_all("render_3d");
    fs::create_directories("render_3d");
    const std::string scene = std::string(IBDEM_TEST_DATA) + "/regression/render_scene_3d.toml";
    REQUIRE(run("run " + scene + " --out render_3d/run --threads 1 --quiet", "render_3d/run_log.txt") == 0);
    return fs::path("render_3d/run");
  }();
  return dir;
}

Pixels frame2(const fs::path& dir, const std::string& options) {
  INFO(options << "\n" << slurp("render_3d/render_log.txt"));
  REQUIRE(run("render " + dir.string() + " --frame 2 --width 480 --height 300 " + options, "render_3d/render_log.txt") ==
          0);
  return read_png(dir / "renders" / "frame_000002.png");
}

const auto warm = [](int r, int g, int b) { return r > b + 60 && r > 100 && !(g > 220 && b > 160); };
const auto section = [](int r, int g, int b) {
  return (b > r + 30 && b > 80) || (r > 240 && g > 230 && b > 160 && b < 220);  // void fraction map
};
const auto grey = [](int r, int g, int b) { return std::abs(r - 140) <= 3 && std::abs(g - 140) <= 3 && std::abs(b - 140) <= 3; };

}  // namespace

TEST_CASE("3-D: the side view shows the gas section, the particles near it and the pipe", "[unit][render]") {
  const Pixels side = frame2(pipe_run(), "");
  CHECK(side.width == 480);
  CHECK(side.height == 300);
  const std::size_t sec = count(side, section, 0, 0.85), particles = count(side, warm, 0, 0.85);
  INFO("section " << sec << ", particles " << particles);
  CHECK(sec > 15000);       // the y = 1.5 mm plane fills much of the 6 x 3 mm view (21,000 px)
  CHECK(particles > 3000);  // those within a diameter of it, lit spheres
  const Pixels all = frame2(pipe_run(), "--particles all");
  CHECK(count(all, warm, 0, 0.85) > particles + 1000);  // all 500 particles
  // Without the pipe (its entries dropped from series.pvd) the frame changes.
  const fs::path bare = "render_3d/no_bodies";
  fs::remove_all(bare);
  fs::copy(pipe_run(), bare, fs::copy_options::recursive);
  const std::string pvd = slurp(bare / "series.pvd");
  std::ofstream(bare / "series.pvd") << std::regex_replace(pvd, std::regex(R"(\s*<DataSet[^>]*group="bodies"[^>]*/>)"), "");
  const Pixels no_pipe = frame2(bare, "");
  INFO("differ " << differ(side, no_pipe));
  CHECK(differ(side, no_pipe) > 0.05);
}

TEST_CASE("3-D: the four camera presets and the section option", "[unit][render]") {
  std::vector<Pixels> views;
  for (const char* v : {"side", "top", "end", "iso"}) {
    views.push_back(frame2(pipe_run(), std::string("--view ") + v));
    INFO(v);
    CHECK(count(views.back(), section, 0, 0.85) > 5000);
  }
  for (std::size_t i = 0; i < views.size(); ++i)
    for (std::size_t j = i + 1; j < views.size(); ++j) {
      INFO(i << " vs " << j);
      CHECK(differ(views[i], views[j]) > 0.1);
    }
  // Seen along the pipe, the section x = 3 mm shows the solid outside the pipe in grey.
  CHECK(count(views[2], grey) > 3000);
  const Pixels low = frame2(pipe_run(), "--section y=0.0006");
  CHECK(differ(low, views[0]) > 0.05);
  CHECK(run("render " + pipe_run().string() + " --section y=0.01", "render_3d/bad_log.txt") == 2);
  CHECK(slurp("render_3d/bad_log.txt").find("--section y=0.01: outside the gas grid (y from 0 to 0.003 m)") !=
        std::string::npos);
}
