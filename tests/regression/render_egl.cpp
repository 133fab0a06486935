// `ibdem render --backend egl` (docs/rendering.md "The EGL back end"): runs
// ibdem-render-egl (EGL surfaceless, glvnd libOpenGL, no OSMesa), whose
// images match the OSMesa ones; without the helper beside ibdem: exit 2.
#include <catch2/catch.hpp>

#include <cstdio>

#include "render_images.hpp"

using namespace render_test;

namespace {

const fs::path& tiny() {
  static const fs::path dir = tiny_run_in("render_egl");
  return dir;
}

const fs::path helper = fs::path(IBDEM_BINARY).parent_path() / "ibdem-render-egl";

Pixels render_with(const std::string& backend, const std::string& options) {
  const fs::path png = tiny() / "renders" / "frame_000002.png";
  fs::remove(png);
  const std::string log = "render_egl/log_" + backend + ".txt";
  INFO(slurp(log));
  REQUIRE(run("render " + tiny().string() + " --frame 2 --backend " + backend + " " + options, log) == 0);
  return read_png(png);
}

}  // namespace

TEST_CASE("--backend egl draws the same frame as osmesa", "[unit][render]") {
  REQUIRE(fs::exists(helper));
  const std::string options = "--width 640 --height 400 --color-by material";
  const Pixels egl = render_with("egl", options);
  CHECK(slurp("render_egl/log_egl.txt").find("EGL surfaceless: llvmpipe") != std::string::npos);
  CHECK(egl.width == 640);
  CHECK(egl.height == 400);
  const Census c = census(egl);
  CHECK(c.lit > 640 * 400 / 4);  // not black
  CHECK(c.gas_pale > 20000);
  const Pixels osmesa = render_with("osmesa", options);
  // The same Mesa llvmpipe rasterizer behind both: at most 0.5 % of the
  // pixels may differ by more than 16 in a channel (in practice none).
  INFO("differ " << differ(egl, osmesa));
  CHECK(differ(egl, osmesa) < 0.005);
}

TEST_CASE("ibdem-render-egl does not load OSMesa; a missing helper is bad input", "[unit][render]") {
  REQUIRE(fs::exists(helper));
  const std::string libs = output_of("ldd " + helper.string());
  INFO(libs);
  CHECK(libs.find("libEGL.so") != std::string::npos);
  CHECK(libs.find("libOSMesa") == std::string::npos);
  // The helper itself refuses osmesa (that is ibdem's own back end).
  const std::string out = output_of(helper.string() + " " + tiny().string() + " --backend osmesa 2>&1; echo rc=$?");
  CHECK(out.find("this executable draws with egl") != std::string::npos);
  CHECK(out.find("rc=2") != std::string::npos);
  // An ibdem with no helper beside it.
  fs::create_directories("render_egl/alone");
  fs::copy_file(IBDEM_BINARY, "render_egl/alone/ibdem", fs::copy_options::overwrite_existing);
  const std::string alone = output_of("render_egl/alone/ibdem render " + tiny().string() + " --backend egl 2>&1; echo rc=$?");
  INFO(alone);
  CHECK(alone.find("ibdem-render-egl not found") != std::string::npos);
  CHECK(alone.find("rc=2") != std::string::npos);
}
