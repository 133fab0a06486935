// `ibdem render` (docs/rendering.md): a tiny 2-D run with gas and a
// cylinder, made with the real binary, rendered headless (no DISPLAY) on
// OSMesa; the PNG has the requested size, is not all black, and shows both
// the gas colour map and the particles. The binary lists libOSMesa ahead of
// libGL/libOpenGL among its NEEDED libraries (else: black images, no error).
// Bad input exits 2. (3-D frames: render_3d.cpp.)
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "render_images.hpp"

namespace fs = std::filesystem;
using namespace render_test;

namespace {

const fs::path& tiny_run() {
  static const fs::path dir = tiny_run_in("render_test");
  return dir;
}

}  // namespace

TEST_CASE("render the last frame and a chosen one of a 2-D run with gas and a body", "[unit][render]") {
  const fs::path& dir = tiny_run();
  REQUIRE(fs::exists(dir / "series.pvd"));
  REQUIRE(run("render " + dir.string() + " --width 640 --height 400", "render_test/render_log.txt") == 0);
  const fs::path last = dir / "renders" / "frame_000002.png";  // frames at 0, 1 and 2 ms: the last is 2
  REQUIRE(fs::exists(last));
  const Pixels px = read_png(last);
  CHECK(px.width == 640);
  CHECK(px.height == 400);
  const Census c = census(px);
  INFO("distinct " << c.distinct << ", lit " << c.lit << ", warm " << c.warm << ", blue " << c.gas_blue << ", pale "
                   << c.gas_pale << "\n" << slurp("render_test/render_log.txt"));
  CHECK(c.lit > 640 * 400 / 4);     // not black: the domain fills much of the frame
  CHECK(c.distinct > 30);           // colour map, band colours, text, scalar bar
  CHECK(c.warm > 3000);             // 300 particles of about 17 px
  CHECK(c.gas_blue > 2000);         // the bed's void fraction
  CHECK(c.gas_pale > 20000);        // the freeboard (void fraction 1)

  REQUIRE(run("render " + dir.string() + " --frame 0 --width 320 --height 240", "render_test/render0_log.txt") == 0);
  const Pixels p0 = read_png(dir / "renders" / "frame_000000.png");
  CHECK(p0.width == 320);
  CHECK(p0.height == 240);
  CHECK(census(p0).warm > 300);
}

TEST_CASE("render --all writes one PNG per frame", "[unit][render]") {
  const fs::path& dir = tiny_run();
  fs::remove_all(dir / "renders");
  REQUIRE(run("render " + dir.string() + " --all --width 200 --height 120", "render_test/render_all_log.txt") == 0);
  for (const char* f : {"frame_000000.png", "frame_000001.png", "frame_000002.png"})
    CHECK(fs::exists(dir / "renders" / f));
}

TEST_CASE("render --all skips frames whose files are not in the folder (a run continued from a saved state)",
          "[unit][render]") {
  const fs::path& dir = tiny_run();
  fs::remove_all("render_test/partial");
  fs::copy(dir, "render_test/partial", fs::copy_options::recursive);
  fs::remove_all("render_test/partial/renders");
  for (const char* f : {"particles_000000.vtu", "particles_000001.vtu", "gas_000001.vti"})
    REQUIRE(fs::remove(fs::path("render_test/partial/frames") / f));
  REQUIRE(run("render render_test/partial --all --width 200 --height 120", "render_test/partial_log.txt") == 0);
  const std::string log = slurp("render_test/partial_log.txt");
  INFO(log);
  CHECK(log.find("2 of 3 frames listed in series.pvd are not in frames/") != std::string::npos);
  CHECK(fs::exists("render_test/partial/renders/frame_000002.png"));
  CHECK_FALSE(fs::exists("render_test/partial/renders/frame_000000.png"));
  CHECK_FALSE(fs::exists("render_test/partial/renders/frame_000001.png"));
  // One chosen frame that is not there is an error naming the file.
  CHECK(run("render render_test/partial --frame 1", "render_test/partial_log.txt") == 2);
  CHECK(slurp("render_test/partial_log.txt").find("particles_000001.vtu: listed in series.pvd but missing") !=
        std::string::npos);
  // None there: exit 2.
  fs::remove("render_test/partial/frames/particles_000002.vtu");
  CHECK(run("render render_test/partial --all", "render_test/partial_log.txt") == 2);
  CHECK(slurp("render_test/partial_log.txt").find("none of the 3 frames") != std::string::npos);
}

TEST_CASE("render: bad input exits 2 with a message", "[unit][render]") {
  const fs::path& dir = tiny_run();
  fs::create_directories("render_test/empty");
  // A run whose last particles file is damaged.
  fs::remove_all("render_test/damaged");
  fs::copy(dir, "render_test/damaged", fs::copy_options::recursive);
  std::ofstream("render_test/damaged/frames/particles_000002.vtu") << "not VTK\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"render render_test/no_such_dir", "no such run folder"},
      {"render render_test/empty", "series.pvd"},
      {"render " + dir.string() + " --frame 7", "--frame 7"},
      {"render " + dir.string() + " --width 0", "--width"},
      {"render " + dir.string() + " --colour red", "unknown option"},
      {"render", "no run folder"},
      {"render render_test/damaged", "particles_000002.vtu: cannot read the VTK file"},
      {"render render_test/damaged --backend egl", "particles_000002.vtu: cannot read the VTK file"},
  };
  for (const auto& [args, message] : cases) {
    INFO(args);
    CHECK(run(args, "render_test/bad_log.txt") == 2);
    CHECK(slurp("render_test/bad_log.txt").find(message) != std::string::npos);
  }
}

TEST_CASE("the binary lists libOSMesa before any libGL/libOpenGL among its NEEDED libraries", "[unit][render]") {
  const std::string cmd = std::string("readelf -d ") + IBDEM_BINARY;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::vector<std::string> needed;
  char line[512];
  while (std::fgets(line, sizeof line, p)) {
    const std::string s(line);
    const auto a = s.find("(NEEDED)"), l = s.find('['), r = s.find(']');
    if (a != std::string::npos && l != std::string::npos && r > l) needed.push_back(s.substr(l + 1, r - l - 1));
  }
  REQUIRE(pclose(p) == 0);
  std::size_t osmesa = needed.size();
  for (std::size_t i = 0; i < needed.size(); ++i)
    if (needed[i].rfind("libOSMesa", 0) == 0 && osmesa == needed.size()) osmesa = i;
  REQUIRE(osmesa < needed.size());
  for (std::size_t i = 0; i < needed.size(); ++i) {
    INFO(needed[i]);
    if (needed[i].rfind("libGL.", 0) == 0 || needed[i].rfind("libOpenGL", 0) == 0 || needed[i].rfind("libGLX", 0) == 0)
      CHECK(i > osmesa);
  }
}
