#pragma once
// Shared by the render tests: running the real binary without DISPLAY,
// reading PNGs back, and counting pixels by colour class.
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "png_image.hpp"

namespace render_test {

namespace fs = std::filesystem;

// Runs `ibdem ARGS` without DISPLAY (and with the VAR=VALUE settings
// `env`), output to `log`; its exit code.
inline int run(const std::string& args, const std::string& log, const std::string& env = "") {
  const std::string cmd = "env -u DISPLAY OMP_WAIT_POLICY=passive " + env + " " + std::string(IBDEM_BINARY) + " " +
                          args + " > " + log + " 2>&1";
  const int s = std::system(cmd.c_str());
  return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The tiny 2-D run of render_scene.toml (two materials, gas, a cylinder;
// frames at 0, 1 and 2 ms), made in ROOT/run (ROOT emptied first).
inline fs::path tiny_run_in(const fs::path& root) {
  fs::remove_all(root);
  fs::create_directories(root);
  const std::string scene = std::string(IBDEM_TEST_DATA) + "/regression/render_scene.toml";
  const fs::path dir = root / "run";
  const int rc = run("run " + scene + " --out " + dir.string() + " --threads 1 --quiet", (root / "run_log.txt").string());
  if (rc != 0) throw std::runtime_error("ibdem run " + scene + " failed: " + slurp(root / "run_log.txt"));
  return dir;
}

using Pixels = ibdem::test::PngImage;  // rows from the bottom (VTK's order)

inline Pixels read_png(const fs::path& p) { return ibdem::test::read_png_image(p.string()); }

// Pixels in [x0, x1) x [y0, y1) (fractions of the size, y from the bottom) for which `pick` holds.
inline std::size_t count(const Pixels& px, const std::function<bool(int, int, int)>& pick, double x0 = 0,
                         double x1 = 1, double y0 = 0, double y1 = 1) {
  std::size_t n = 0;
  for (int y = static_cast<int>(y0 * px.height); y < static_cast<int>(y1 * px.height); ++y)
    for (int x = static_cast<int>(x0 * px.width); x < static_cast<int>(x1 * px.width); ++x) {
      const unsigned char* p = px.at(x, y);
      if (pick(p[0], p[1], p[2])) ++n;
    }
  return n;
}

// The fraction of pixels whose channels differ by more than 16 somewhere
// (1 if the sizes differ).
inline double differ(const Pixels& a, const Pixels& b) {
  if (a.rgb.size() != b.rgb.size() || a.rgb.empty()) return 1.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < a.rgb.size(); i += 3)
    for (int c = 0; c < 3; ++c)
      if (std::abs(a.rgb[i + c] - b.rgb[i + c]) > 16) {
        ++n;
        break;
      }
  return static_cast<double>(n) / (a.rgb.size() / 3);
}

// Everything a shell command prints on stdout.
inline std::string output_of(const std::string& cmd) {
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[512];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    pclose(p);
  }
  return out;
}

struct Census {
  std::size_t distinct = 0, lit = 0, warm = 0, gas_blue = 0, gas_pale = 0;
};

// Particles are warm (red, orange, pink, dark red: red well above blue);
// the gas map runs from dark blue (blue above red) to pale yellow.
inline Census census(const Pixels& px) {
  Census c;
  std::set<unsigned> colours;
  for (std::size_t i = 0; i + 2 < px.rgb.size(); i += 3) {
    const int r = px.rgb[i], g = px.rgb[i + 1], b = px.rgb[i + 2];
    colours.insert(static_cast<unsigned>(r << 16 | g << 8 | b));
    if (r + g + b > 90) ++c.lit;
    if (r > b + 60 && r > 100 && !(g > 220 && b > 160)) ++c.warm;
    if (b > r + 30 && b > 80) ++c.gas_blue;
    if (r > 240 && g > 230 && b > 160 && b < 220) ++c.gas_pale;
  }
  c.distinct = colours.size();
  return c;
}

}  // namespace render_test
