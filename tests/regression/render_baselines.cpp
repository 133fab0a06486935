// Image regression (docs/rendering.md "Baseline images"): fixed frames
// (tests/render/fixtures: frame 2 of the 2-D bed and of the 3-D pipe test
// runs, committed as VTK files so that no simulation runs) rendered with
// fixed options and compared with tests/render/baselines/<case>.png.
//
// A case passes when fewer than 0.5 % of the pixels differ by more than 16
// (of 255) in some channel. Exact equality would hold on this machine
// (llvmpipe is deterministic) but break on another Mesa, LLVM or CPU
// (other rasterizer paths change edge pixels and shading by a few levels)
// or FreeType (glyph edges); 16 levels absorbs that, and 0.5 % of a
// 480 x 300 frame (720 pixels) is less than any real change: the iso-line
// alone covers about 1,200 pixels, an arrow field several thousand.
//
// On failure the new image and a difference image (differing pixels red on
// the darkened baseline) are written beside the test, their paths printed.
// IBDEM_UPDATE_BASELINES=1 writes the new images over the baselines.
#include <catch2/catch.hpp>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>

#include <cstdlib>
#include <iostream>

#include "render_images.hpp"

using namespace render_test;

namespace {

struct Case {
  const char* name;
  const char* fixture;
  const char* options;
};

const Case kCases[] = {
    {"bed_2d_default", "bed_2d", ""},
    {"bed_2d_material_pressure", "bed_2d", "--color-by material --field pressure --arrows 2"},
    {"bed_2d_speed", "bed_2d", "--color-by speed --field speed --arrows 0"},
    {"pipe_3d_side", "pipe_3d", ""},
    {"pipe_3d_end", "pipe_3d", "--view end"},
    {"pipe_3d_iso_speed", "pipe_3d", "--view iso --field speed --particles all"},
};

constexpr double kMaxFraction = 0.005;

const fs::path kSource = fs::path(IBDEM_TEST_DATA) / "render";

void write_png(const Pixels& p, const fs::path& file) {
  vtkNew<vtkImageData> img;
  img->SetDimensions(p.width, p.height, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  std::copy(p.rgb.begin(), p.rgb.end(), static_cast<unsigned char*>(img->GetScalarPointer()));
  vtkNew<vtkPNGWriter> w;
  w->SetFileName(file.c_str());
  w->SetInputData(img);
  w->Write();
}

// Differing pixels in red, the rest the baseline darkened to a third.
Pixels difference_image(const Pixels& base, const Pixels& now) {
  Pixels d = base;
  for (std::size_t i = 0; i + 2 < d.rgb.size(); i += 3) {
    bool differs = false;
    for (int c = 0; c < 3; ++c) differs = differs || std::abs(base.rgb[i + c] - now.rgb[i + c]) > 16;
    for (int c = 0; c < 3; ++c) d.rgb[i + c] = differs ? (c == 0 ? 255 : 0) : base.rgb[i + c] / 3;
  }
  return d;
}

// Renders a case with `backend` in the test's folder; the image.
Pixels render_case(const Case& c, const std::string& backend) {
  const fs::path dir = fs::path("render_baselines") / backend / c.name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  fs::copy(kSource / "fixtures" / c.fixture, dir, fs::copy_options::recursive);
  const std::string log = dir.string() + "_log.txt";
  INFO(slurp(log));
  REQUIRE(run("render " + dir.string() + " --width 480 --height 300 --backend " + backend + " " + c.options, log) == 0);
  return read_png(dir / "renders" / "frame_000000.png");
}

void compare(const Case& c, const std::string& backend) {
  INFO(c.name << " (" << backend << "): ibdem render DIR --width 480 --height 300 " << c.options);
  const Pixels now = render_case(c, backend);
  const fs::path base_png = kSource / "baselines" / (std::string(c.name) + ".png");
  if (std::getenv("IBDEM_UPDATE_BASELINES") && backend == "osmesa") {
    write_png(now, base_png);
    WARN("wrote the baseline " << base_png.string());
    return;
  }
  REQUIRE(fs::exists(base_png));
  const Pixels base = read_png(base_png);
  REQUIRE(base.width == now.width);
  REQUIRE(base.height == now.height);
  const double f = differ(base, now);
  if (f >= kMaxFraction) {
    const fs::path out = fs::absolute(fs::path("render_baselines") / backend);
    write_png(now, out / (std::string(c.name) + ".new.png"));
    write_png(difference_image(base, now), out / (std::string(c.name) + ".diff.png"));
    const std::string paths = "  new image  " + (out / (std::string(c.name) + ".new.png")).string() +
                              "\n  difference " + (out / (std::string(c.name) + ".diff.png")).string() +
                              "\n  baseline   " + base_png.string();
    std::cerr << c.name << " (" << backend << "):\n" << paths << "\n";  // unwrapped, to copy
    FAIL_CHECK(100 * f << " % of the pixels differ by more than 16 (limit " << 100 * kMaxFraction << " %)\n" << paths);
  }
}

}  // namespace

TEST_CASE("render baselines: osmesa", "[unit][render]") {
  for (const Case& c : kCases) compare(c, "osmesa");
}

TEST_CASE("render baselines: egl gives the same images", "[unit][render]") {
  if (!IBDEM_EGL_BUILT) {  // configured with -DIBDEM_EGL=OFF, on purpose
    WARN("built with IBDEM_EGL=OFF: EGL not compared");
    return;
  }
  // Built with EGL (the default, which the install script provides): the
  // helper must be there.
  REQUIRE(fs::exists(fs::path(IBDEM_BINARY).parent_path() / "ibdem-render-egl"));
  for (const Case& c : kCases) compare(c, "egl");
}

TEST_CASE("the comparison tells the cases apart", "[unit][render]") {
  // Every pair of baselines differs by more than the limit, so a render
  // that drew another case's content (or nothing) could not pass.
  std::vector<Pixels> b;
  for (const Case& c : kCases) b.push_back(read_png(kSource / "baselines" / (std::string(c.name) + ".png")));
  for (std::size_t i = 0; i < b.size(); ++i) {
    REQUIRE(b[i].width == 480);
    for (std::size_t j = i + 1; j < b.size(); ++j) {
      INFO(kCases[i].name << " vs " << kCases[j].name);
      CHECK(differ(b[i], b[j]) > 10 * kMaxFraction);
    }
  }
}
