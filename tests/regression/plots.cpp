// `ibdem plot` (docs/plots.md): probe CSVs written by hand in a temporary
// run folder (with a minimal scene.resolved.toml for the probe types) and a
// tiny real run, plotted headless by the binary. The PNGs have the asked
// size, a white background, dark axes and text, and the series colours
// where the data put them: a rising line in the lower left and upper right,
// a falling one the other way round, a second y axis for the body
// displacement, two colours for two runs, the tallest histogram bar in the
// middle. Summary-only and empty probes are skipped with the reason; bad
// input exits 2 with a message naming the file, line, probe or option.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ibdem_command.hpp"
#include "png_image.hpp"

namespace fs = std::filesystem;
using ibdem::test::PngImage;
using ibdem::test::read_png_image;

namespace {

const fs::path kRoot = "plots_test";

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::string probe_entry(const std::string& name, const std::string& type) {
  return "[[probes]]\nname = '" + name + "'\ntype = '" + type + "'\n\n";
}

// A rising (sign = +1) or falling (-1) linear series from 0 to 0.1 s.
std::string series(const std::string& header, int rows, auto value) {
  std::string s = header + "\n";
  char buf[256];
  for (int i = 0; i < rows; ++i) {
    const double f = static_cast<double>(i) / (rows - 1);
    std::snprintf(buf, sizeof buf, "%.9g,%s\n", 0.1 * f, value(f).c_str());
    s += buf;
  }
  return s;
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// A run folder with a relative height (rising or falling, 0 to 2 mm), an
// annulus whose top rises 0.40 -> 0.60, bottom falls 0.60 -> 0.40 and whose
// body moves 1 mm in x and back, a histogram with its tallest bin in the
// middle, a residence index without a CSV and a gas mass with a header only.
fs::path make_run(const std::string& name, int sign) {
  const fs::path dir = kRoot / name;
  fs::remove_all(dir);
  write(dir / "scene.resolved.toml",
        "[scene]\nname = '" + name + "'\n\n" + probe_entry("rise", "relative_height") +
            probe_entry("annulus", "annulus_void_fraction") + probe_entry("speeds", "velocity_histogram") +
            probe_entry("residence", "residence_index") + probe_entry("mass", "gas_mass"));
  write(dir / "probes" / "rise.csv", series("t,dh", 21, [&](double f) {
          return num(2e-3 * (sign > 0 ? f : 1 - f));
        }));
  write(dir / "probes" / "annulus.csv", series("t,top,bottom,body_x,body_y", 21, [&](double f) {
          return num(0.4 + 0.2 * f) + "," + num(0.6 - 0.2 * f) + "," + num(0.003 + 1e-3 * std::sin(3.14159265358979 * f)) + ",0.0038";
        }));
  write(dir / "probes" / "speeds.csv",
        "bin_lower,bin_upper,fraction\n0,0.05,0.1\n0.05,0.1,0.15\n0.1,0.15,0.5\n0.15,0.2,0.15\n0.2,0.25,0.1\n");
  write(dir / "probes" / "mass.csv", "t,mass\n");
  return dir;
}

bool near(const unsigned char* px, const int rgb[3], int tol = 45) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(px[c] - rgb[c]) > tol) return false;
  return true;
}

const int kBlue[3] = {31, 119, 180}, kOrange[3] = {255, 127, 14}, kGreen[3] = {44, 160, 44};

// Pixels of a colour in the left or right third of the image, split into
// its lower and upper half (y = 0 at the bottom).
struct Quadrants {
  long left_low = 0, left_high = 0, right_low = 0, right_high = 0, middle_high = 0, all = 0;
};

Quadrants locate(const PngImage& im, const int rgb[3]) {
  Quadrants q;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      if (!near(im.at(x, y), rgb)) continue;
      ++q.all;
      const bool high = y >= im.height / 2;
      if (x < im.width / 3) (high ? q.left_high : q.left_low)++;
      else if (x >= 2 * im.width / 3) (high ? q.right_high : q.right_low)++;
      else if (high) ++q.middle_high;
    }
  return q;
}

struct Tones {
  long white = 0, dark = 0, coloured = 0;
};

Tones tones(const PngImage& im) {
  Tones t;
  for (std::size_t i = 0; i + 2 < im.rgb.size(); i += 3) {
    const int r = im.rgb[i], g = im.rgb[i + 1], b = im.rgb[i + 2];
    if (r > 245 && g > 245 && b > 245) ++t.white;
    if (r < 70 && g < 70 && b < 70) ++t.dark;
    if (std::max({r, g, b}) - std::min({r, g, b}) > 80) ++t.coloured;
  }
  return t;
}

void check_rising(const Quadrants& q) {
  CHECK(q.left_low > 50);
  CHECK(q.right_high > 50);
  CHECK(q.left_low > 4 * q.left_high);
  CHECK(q.right_high > 4 * q.right_low);
}

void check_falling(const Quadrants& q) {
  CHECK(q.left_high > 50);
  CHECK(q.right_low > 50);
  CHECK(q.left_high > 4 * q.left_low);
  CHECK(q.right_low > 4 * q.right_high);
}

}  // namespace

TEST_CASE("plot every probe of a run: one PNG each, summary-only and empty probes skipped", "[unit][plots]") {
  const fs::path run = make_run("air", +1);
  const auto r = run_ibdem("plot " + run.string() + " --width 640 --height 400");
  INFO(r.out);
  REQUIRE(r.code == 0);
  for (const char* f : {"plot_rise.png", "plot_annulus.png", "plot_speeds.png"}) {
    INFO(f);
    const PngImage im = read_png_image((run / "renders" / f).string());
    CHECK(im.width == 640);
    CHECK(im.height == 400);
  }
  CHECK(!fs::exists(run / "renders" / "plot_residence.png"));
  CHECK(!fs::exists(run / "renders" / "plot_mass.png"));
  CHECK(r.out.find("plot residence: skipped") != std::string::npos);
  CHECK(r.out.find("no probes/residence.csv") != std::string::npos);
  CHECK(r.out.find("plot mass: skipped") != std::string::npos);
  CHECK(r.out.find("mass.csv has no rows") != std::string::npos);
  CHECK(r.out.find("3 plot(s) written, 2 probe(s) skipped") != std::string::npos);
  // Times below a second in ms, lengths in mm.
  CHECK(r.out.find("x: t (ms); y: relative height dh (mm)") != std::string::npos);

  // A rising line: lower left to upper right, on white with dark axes and labels.
  const PngImage im = read_png_image((run / "renders" / "plot_rise.png").string());
  const Tones t = tones(im);
  CHECK(t.white > 640 * 400 / 2);
  CHECK(t.dark > 1500);
  check_rising(locate(im, kBlue));
  CHECK(locate(im, kOrange).all == 0);  // one line: no legend, no other colour
}

TEST_CASE("plot at the default size; --out and --title", "[unit][plots]") {
  const fs::path run = make_run("sized", +1);
  const fs::path out = kRoot / "elsewhere" / "height.png";
  fs::remove_all(out.parent_path());
  const auto r = run_ibdem("plot " + run.string() + " --probe rise --out " + out.string() + " --title 'Fig. 12'");
  INFO(r.out);
  REQUIRE(r.code == 0);
  const PngImage im = read_png_image(out.string());
  CHECK(im.width == 1280);
  CHECK(im.height == 720);
  check_rising(locate(im, kBlue));
  CHECK(!fs::exists(run / "renders" / "plot_rise.png"));
}

TEST_CASE("plot two runs: one line per run, in two colours, with a legend", "[unit][plots]") {
  const fs::path a = make_run("air", +1), b = make_run("vacuum", -1);
  const auto r = run_ibdem("plot " + a.string() + " " + b.string() + " --probe rise --labels air,vacuum --width 800 --height 500");
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("2 lines: air, vacuum") != std::string::npos);
  const fs::path png = a / "renders" / "plot_rise_overlay.png";
  const PngImage im = read_png_image(png.string());
  CHECK(im.width == 800);
  CHECK(im.height == 500);
  {
    INFO("air: rising, blue");
    check_rising(locate(im, kBlue));
  }
  {
    INFO("vacuum: falling, orange");
    check_falling(locate(im, kOrange));
  }
}

TEST_CASE("plot two runs without --probe: the probes of the first run, skipped where the other lacks them",
          "[unit][plots]") {
  const fs::path a = make_run("full", +1), b = make_run("short", -1);
  write(b / "scene.resolved.toml", probe_entry("rise", "relative_height"));
  for (const char* f : {"annulus.csv", "speeds.csv", "mass.csv"}) fs::remove(b / "probes" / f);
  fs::remove(a / "renders" / "plot_rise_overlay.png");
  const auto r = run_ibdem("plot " + a.string() + " " + b.string() + " --width 400 --height 300");
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("plot annulus: skipped, not a probe of " + b.string()) != std::string::npos);
  CHECK(r.out.find("2 lines: full, short") != std::string::npos);
  CHECK(r.out.find("1 plot(s) written, 4 probe(s) skipped") != std::string::npos);
  const PngImage im = read_png_image((a / "renders" / "plot_rise_overlay.png").string());
  CHECK(im.width == 400);
  CHECK(locate(im, kOrange).all > 100);
}

TEST_CASE("plot an annulus: the void fractions on the left axis, the body displacement on the right", "[unit][plots]") {
  const fs::path run = make_run("moving", +1);
  const auto r = run_ibdem("plot " + run.string() + " --probe annulus --width 800 --height 500");
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("y: void fraction top, bottom (-); right y: body displacement body_x (mm)") != std::string::npos);
  CHECK(r.out.find("body_y") == std::string::npos);  // it does not move: not drawn
  const PngImage im = read_png_image((run / "renders" / "plot_annulus.png").string());
  // On one axis with the mm values the fractions would lie flat near the bottom.
  {
    INFO("top: rising, blue");
    check_rising(locate(im, kBlue));
  }
  {
    INFO("bottom: falling, orange");
    check_falling(locate(im, kOrange));
  }
  {
    INFO("body_x: out and back on its own axis, green, dashed");
    const Quadrants g = locate(im, kGreen);
    CHECK(g.left_low > 20);
    CHECK(g.middle_high > 20);
    CHECK(g.right_low > 20);
  }
  // --columns picks the lines; a column of another probe type is refused.
  const auto one = run_ibdem("plot " + run.string() + " --probe annulus --columns top --out " +
                             (kRoot / "top.png").string());
  INFO(one.out);
  REQUIRE(one.code == 0);
  const PngImage top = read_png_image((kRoot / "top.png").string());
  check_rising(locate(top, kBlue));
  CHECK(locate(top, kGreen).all == 0);
}

TEST_CASE("plot a velocity histogram: bars of one run, steps of two", "[unit][plots]") {
  const fs::path a = make_run("mu03", +1), b = make_run("mu005", +1);
  write(b / "probes" / "speeds.csv", "bin_lower,bin_upper,fraction\n0,0.05,0.7\n0.05,0.1,0.2\n0.1,0.15,0.1\n");
  auto r = run_ibdem("plot " + a.string() + " --probe speeds --width 600 --height 400");
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("x: speed |v| (m/s); y: number fraction") != std::string::npos);  // component: magnitude
  const PngImage bars = read_png_image((a / "renders" / "plot_speeds.png").string());
  const Quadrants q = locate(bars, kBlue);
  CHECK(q.all > 600 * 400 / 10);          // filled bars
  CHECK(q.middle_high > 1000);  // the tallest bar, in the middle
  CHECK(q.middle_high > 10 * (q.left_high + q.right_high));

  r = run_ibdem("plot " + a.string() + " " + b.string() + " --probe speeds --width 600 --height 400");
  REQUIRE(r.code == 0);
  const PngImage steps = read_png_image((a / "renders" / "plot_speeds_overlay.png").string());
  const Quadrants qa = locate(steps, kBlue), qb = locate(steps, kOrange);
  CHECK(qa.all < 600 * 400 / 20);  // lines, not bars
  CHECK(qa.middle_high > 50);      // mu03 peaks in the middle
  CHECK(qa.right_low > 50);        // and has fast bins
  CHECK(qb.left_high > 50);        // mu005 peaks at the slow end
  CHECK(qb.right_low < 20);        // and has no fast bins
}

TEST_CASE("plot every probe of a real run", "[unit][plots]") {
  fs::remove_all(kRoot / "real");
  const std::string scene = std::string(IBDEM_TEST_DATA) + "/regression/plot_scene.toml";
  auto r = run_ibdem("run " + scene + " --out " + (kRoot / "real").string() + " --threads 1 --quiet");
  INFO(r.out);
  REQUIRE(r.code == 0);
  r = run_ibdem("plot " + (kRoot / "real").string() + " --width 480 --height 320");
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("8 plot(s) written\n") != std::string::npos);
  CHECK(r.out.find("y: pressure p") != std::string::npos);               // gas_point: p and,
  CHECK(r.out.find("right y: void fraction (-)") != std::string::npos);  // on the right, the void fraction
  CHECK(r.out.find("id 5 y") != std::string::npos);                      // a trace of two particles
  for (const char* p : {"annulus", "point", "dp", "speeds", "mass", "two", "residence", "tube"}) {
    INFO(p);
    const PngImage im = read_png_image((kRoot / "real" / "renders" / ("plot_" + std::string(p) + ".png")).string());
    CHECK(im.width == 480);
    CHECK(im.height == 320);
    const Tones t = tones(im);
    CHECK(t.dark > 300);
    CHECK(t.coloured > 100);
  }
}

TEST_CASE("plot values that vary in their 6th digit with an offset; gaps where a value is nan", "[unit][plots]") {
  const fs::path run = kRoot / "offset";
  fs::remove_all(run);
  write(run / "scene.resolved.toml", probe_entry("point", "gas_point"));
  write(run / "probes" / "point.csv", series("t,p,rho,ux,uy,void_fraction", 21, [](double f) {
          return num(101325.2 + 0.5 * f) + ",1.2,0,0," + (f > 0.4 && f < 0.6 ? "nan" : num(0.5 - 0.1 * f));
        }));
  const auto r = run_ibdem("plot " + run.string() + " --width 640 --height 400");
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("y: pressure p - 101325 (Pa); right y: void fraction (-)") != std::string::npos);
  const PngImage im = read_png_image((run / "renders" / "plot_point.png").string());
  check_rising(locate(im, kBlue));
  check_falling(locate(im, kOrange));
}

TEST_CASE("plot: bad input exits 2 with a message", "[unit][plots]") {
  const fs::path run = make_run("good", +1), other = make_run("other", -1);
  const fs::path bad = make_run("bad", +1), cols = make_run("cols", +1), three = make_run("three", +1);
  write(bad / "probes" / "rise.csv", "t,dh\n0,0\n0.1,abc\n");
  write(cols / "probes" / "rise.csv", "t,dh\n0,0\n0.05,1e-3\n0.1,2e-3,7\n");
  write(three / "scene.resolved.toml", probe_entry("point", "gas_point"));
  write(three / "probes" / "point.csv", "t,p,rho,ux,uy,void_fraction\n0,1e5,1.2,0,0,0.4\n0.1,1e5,1.2,0.1,0.1,0.5\n");
  fs::create_directories(kRoot / "empty");
  const fs::path typed = make_run("typed", +1);
  write(typed / "scene.resolved.toml", probe_entry("rise", "gas_mass"));
  const std::string g = run.string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"plot " + (kRoot / "no_such_run").string(), "no_such_run: no such run folder"},
      {"plot " + (kRoot / "empty").string(), "empty has no probes"},
      {"plot " + g + " " + (kRoot / "missing").string() + " --probe rise", "missing: no such run folder"},
      {"plot " + g + " --probe nope", "--probe nope: " + g + " has no such probe; its probes are: rise, annulus"},
      {"plot " + bad.string(), "rise.csv:3: column dh: 'abc' is not a number"},
      {"plot " + cols.string() + " --probe rise", "rise.csv:4: 3 values, expected 2"},
      {"plot " + g + " --probe rise --columns height", "--columns height: " + g + "/probes/rise.csv has no such column"},
      {"plot " + g + " --probe rise --columns t", "that is the x axis"},
      {"plot " + three.string() + " --probe point --columns p,rho,ux", "a plot has two y axes"},
      {"plot " + g + " " + three.string() + " --probe point", "--probe point: " + g + " has no such probe"},
      {"plot " + g + " " + typed.string() + " --probe rise", "rise is a relative_height in " + g + " but a gas_mass in"},
      {"plot " + g + " " + other.string() + " --probe rise --labels one", "--labels has 1 label(s) for 2 run folder(s)"},
      {"plot " + g + " --out x.png", "--out needs --probe NAME"},
      {"plot " + g + " --probe rise --out x.jpg", "expected a file name ending in .png"},
      {"plot " + g + " --width 10", "--width 10"},
      {"plot " + g + " --colour red", "unknown option --colour"},
      {"plot", "no run folder given"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = run_ibdem(args);
    INFO(args << "\n" << r.out);
    CHECK(r.code == 2);
    CHECK(r.out.find(message) != std::string::npos);
  }
}

TEST_CASE("plot: the time axis in ms when the span is below a second, else in s", "[unit][plots]") {
  const fs::path run = kRoot / "times";
  fs::remove_all(run);
  write(run / "scene.resolved.toml", probe_entry("late", "pressure_drop") + probe_entry("long", "pressure_drop"));
  write(run / "probes" / "late.csv", "t,dp\n5.0,10\n5.05,12\n5.1,11\n");  // resumed at 5 s: 100 ms
  write(run / "probes" / "long.csv", "t,dp\n0,10\n1.0,12\n2.0,11\n");
  const auto r = run_ibdem("plot " + run.string() + " --width 320 --height 200");
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("plot_late.png (1 line; x: t (ms); y: pressure drop dp (Pa)") != std::string::npos);
  CHECK(r.out.find("plot_long.png (1 line; x: t (s); y: pressure drop dp (Pa)") != std::string::npos);
}
