// What a 2-D frame shows (docs/rendering.md "What a frame shows"): the
// [render] table of scene.resolved.toml and the options that override it
// (--color-by, --field, --arrows), the material legend, the particle speed
// bar, the grey body cells, the void-fraction iso-line, the velocity arrows
// and the length scale; bad values exit 2 naming the option. Colours are
// exact (flat shading, no multisampling), so pixels are classed by colour.
#include <catch2/catch.hpp>

#include <cmath>
#include <regex>

#include "render_images.hpp"

using namespace render_test;

namespace {

const fs::path& tiny() {
  static const fs::path dir = tiny_run_in("render_content");
  return dir;
}

// Renders frame 2 of `dir` at 640 x 400 with `options`; the image.
Pixels frame2(const fs::path& dir, const std::string& options) {
  const std::string log = (dir.parent_path() / "render_log.txt").string();
  INFO(options);
  REQUIRE(run("render " + dir.string() + " --frame 2 --width 640 --height 400 " + options, log) == 0);
  return read_png(dir / "renders" / "frame_000002.png");
}

auto near(int r0, int g0, int b0) {
  return [=](int r, int g, int b) { return std::abs(r - r0) <= 3 && std::abs(g - g0) <= 3 && std::abs(b - b0) <= 3; };
}
const auto glass_green = near(77, 204, 77);      // material 1 (glass)
const auto bronze_orange = near(242, 140, 26);   // material 0 (bronze)
const auto arrow_green = near(38, 242, 89);
const auto mask_grey = near(140, 140, 140);
const auto white = near(255, 255, 255);
const auto pale = [](int r, int g, int b) { return r > 240 && g > 230 && b > 160 && b < 220; };
const auto gas_blue = [](int r, int g, int b) { return b > r + 30 && b > 80 && !(g > r + 150); };
const auto warm = [](int r, int g, int b) { return r > b + 60 && r > 100 && !(g > 220 && b > 160); };

// The domain part of the frame (left of the sidebar, below the time label) and the sidebar.
std::size_t in_domain(const Pixels& p, const std::function<bool(int, int, int)>& f) {
  return count(p, f, 0.0, 0.85, 0.0, 0.88);
}
std::size_t in_sidebar(const Pixels& p, const std::function<bool(int, int, int)>& f, double y0 = 0, double y1 = 1) {
  return count(p, f, 0.87, 1.0, y0, y1);
}

// The longest horizontal run of white pixels in the lowest fifth of the sidebar.
int longest_white_run(const Pixels& p) {
  int best = 0;
  for (int y = 0; y < p.height / 5; ++y) {
    int run_len = 0;
    for (int x = static_cast<int>(0.87 * p.width); x < p.width; ++x) {
      const unsigned char* c = p.at(x, y);
      run_len = white(c[0], c[1], c[2]) ? run_len + 1 : 0;
      best = std::max(best, run_len);
    }
  }
  return best;
}

}  // namespace

TEST_CASE("default frame: band colours, void fraction, grey body cells, iso-line, arrows, length scale",
          "[unit][render]") {
  const Pixels p = frame2(tiny(), "");
  INFO("glass green " << in_domain(p, glass_green) << ", arrows " << in_domain(p, arrow_green) << ", grey "
                      << in_domain(p, mask_grey) << ", white " << in_domain(p, white));
  CHECK(in_domain(p, warm) > 3000);          // 300 band-coloured particles
  CHECK(in_domain(p, glass_green) < 50);     // not coloured by material
  CHECK(in_domain(p, arrow_green) > 500);    // arrows over 4 x 4 cells
  CHECK(in_domain(p, mask_grey) > 3000);     // the cylinder's cells (r 0.8 mm: ~5 % of the domain)
  CHECK(in_domain(p, white) > 150);          // the iso-line void fraction 0.8 around the bed's pores
  CHECK(in_domain(p, pale) > 20000);         // freeboard
  // 640 x 400: the 6 mm domain spans 384 px (64 px/mm); a fifth of it is
  // 1.2 mm, the sidebar allows 0.96 mm: the scale is 0.5 mm = 32 px.
  const int bar = longest_white_run(p);
  CHECK(bar >= 30);
  CHECK(bar <= 34);
}

TEST_CASE("--color-by material: distinct colours and a legend; --color-by speed: a second colour bar",
          "[unit][render]") {
  const Pixels m = frame2(tiny(), "--color-by material");
  CHECK(in_domain(m, glass_green) > 2000);   // 200 glass particles
  CHECK(in_domain(m, bronze_orange) > 800);  // 100 bronze ones
  CHECK(in_sidebar(m, glass_green) > 20);    // the legend's entries
  CHECK(in_sidebar(m, bronze_orange) > 20);
  const Pixels band = frame2(tiny(), "--color-by band");
  const Pixels speed = frame2(tiny(), "--color-by speed");
  INFO("sidebar warm: band " << in_sidebar(band, warm, 0, 0.5) << ", speed " << in_sidebar(speed, warm, 0, 0.5));
  CHECK(in_sidebar(band, warm, 0, 0.5) < 50);
  CHECK(in_sidebar(speed, warm, 0, 0.5) > 1000);  // dark red to pale yellow
}

TEST_CASE("--field and --arrows override the scene; none draws no gas", "[unit][render]") {
  const Pixels vf = frame2(tiny(), "--field void_fraction");
  const Pixels none = frame2(tiny(), "--field none --arrows 0");
  CHECK(in_domain(none, gas_blue) < 50);
  CHECK(in_domain(none, pale) < 50);
  CHECK(in_domain(none, arrow_green) == 0);
  CHECK(in_domain(none, mask_grey) == 0);
  CHECK(in_domain(none, warm) > 3000);
  const Pixels dense = frame2(tiny(), "--arrows 2");
  CHECK(in_domain(dense, arrow_green) > 0);
  CHECK(in_domain(dense, arrow_green) != in_domain(vf, arrow_green));
  const Pixels p = frame2(tiny(), "--field pressure");
  CHECK(in_domain(p, pale) * 20 < in_domain(vf, pale));  // the void fraction's pale freeboard is gone
  CHECK(in_domain(p, mask_grey) > 3000);
  const Pixels s = frame2(tiny(), "--field speed");
  CHECK(in_domain(s, gas_blue) > 20000);
}

TEST_CASE("the [render] table of scene.resolved.toml sets the defaults", "[unit][render]") {
  const fs::path copy = tiny().parent_path() / "run_material";
  fs::remove_all(copy);
  fs::copy(tiny(), copy, fs::copy_options::recursive);
  fs::remove_all(copy / "renders");
  const fs::path toml = copy / "scene.resolved.toml";
  const std::string text = slurp(toml);
  const auto set = [&](const std::string& s) { std::ofstream(toml) << s; };
  set(std::regex_replace(std::regex_replace(text, std::regex("color_by = 'band'"), "color_by = 'material'"),
                         std::regex("arrows = 4"), "arrows = 0"));
  const Pixels m = frame2(copy, "");
  CHECK(in_domain(m, glass_green) > 2000);
  CHECK(in_domain(m, arrow_green) == 0);
  const Pixels b = frame2(copy, "--color-by band --arrows 4");  // the command line wins
  CHECK(in_domain(b, glass_green) < 50);
  CHECK(in_domain(b, arrow_green) > 500);
  set(std::regex_replace(text, std::regex("field = 'void_fraction'"), "field = 'vorticity'"));
  CHECK(run("render " + copy.string(), (copy / "bad.txt").string()) == 2);
  CHECK(slurp(copy / "bad.txt").find("[render] field = vorticity: expected void_fraction, pressure, speed or none") !=
        std::string::npos);
}

TEST_CASE("render: bad style options exit 2 naming the option and the allowed values", "[unit][render]") {
  const std::string dir = tiny().string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--color-by red", "--color-by red: expected band, material or speed"},
      {"--field vorticity", "--field vorticity: expected void_fraction, pressure, speed or none"},
      {"--arrows -1", "--arrows -1: expected a whole number from 0 to 1000"},
      {"--arrows many", "--arrows many: expected a whole number"},
      {"--arrows", "--arrows needs a value"},
      {"--view front", "--view front: expected side, top, end or iso"},
      {"--section w", "--section w: expected x, y or z"},
      {"--section y=abc", "--section y=abc: expected x, y or z"},
      {"--particles some", "--particles some: expected near or all"},
      {"--fps 0", "--fps 0: expected a whole number from 1 to 120"},
      {"--movie --frame 1", "--movie renders every frame"},
      {"--backend vulkan", "--backend vulkan: expected osmesa or egl"},
  };
  for (const auto& [args, message] : cases) {
    INFO(args);
    CHECK(run("render " + dir + " " + args, "render_content/bad_log.txt") == 2);
    const std::string out = slurp("render_content/bad_log.txt");
    INFO(out);
    CHECK(out.find(message) != std::string::npos);
  }
}
