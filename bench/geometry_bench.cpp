// Geometry costs (docs/geometry.md): the exact signed distance of the
// paper's STL tube and pipe, the distance grids that the scenes build over
// them (make_body_shape, as a run does), the annulus/residence probe queries
// of the static tube, and the set-up time of the quick pneumatic scene.
// Prints medians over --repeat runs.
//
//   build/bench/ibdem_geometry_bench [--repeat 3] [--points 20000] [--no-run] [--exact-only]
//                                    [--ibdem build/ibdem] [--source DIR]
//
// --no-run skips the quick pneumatic scene (run as `ibdem run ... --threads 1`
// from /tmp; its report.json gives timings.setup).
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "ibdem/app/stability.hpp"
#include "ibdem/app/body_shape.hpp"
#include "ibdem/geometry/distance_grid.hpp"
#include "ibdem/geometry/mesh_shape.hpp"
#include "ibdem/scene/loader.hpp"

using namespace ibdem;
using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Random points within `within` of the surface of `shape` (side and caps),
// in 3-D or on z = 0.
std::vector<Vec<3>> points_near(const SolidShape& shape, double within, int count, bool plane, unsigned seed) {
  std::mt19937_64 rng(seed);
  const Vec<3> lo = shape.lower(), hi = shape.upper();
  std::vector<Vec<3>> out;
  while (static_cast<int>(out.size()) < count) {
    Vec<3> x;
    for (int k = 0; k < 3; ++k) x[k] = std::uniform_real_distribution<double>(lo[k] - within, hi[k] + within)(rng);
    if (plane) x[2] = 0;
    if (std::abs(shape.distance(x, nullptr)) <= within) out.push_back(x);
  }
  return out;
}

// ns per distance + normal over the points, median of `repeat` passes.
double query_ns(const SolidShape& shape, const std::vector<Vec<3>>& pts, int repeat) {
  std::vector<double> t;
  volatile double sink = 0;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = Clock::now();
    double s = 0;
    for (const Vec<3>& x : pts) {
      Vec<3> n;
      s += shape.distance(x, &n) + n[0];
    }
    sink = sink + s;
    t.push_back(seconds_since(t0) * 1e9 / pts.size());
  }
  return median(t);
}

double min_radius(const Scene& s) {
  double rmin = 1e300;
  for (double r : species_min_radius(s))
    if (r > 0) rmin = std::min(rmin, r);
  return rmin < 1e299 ? rmin : 1e-4;
}

// "..., 12.3 MB, built in ..." of DistanceGrid::describe().
double described_mb(const std::string& d) {
  std::smatch m;
  return std::regex_search(d, m, std::regex("([0-9.eE+-]+) MB")) ? std::stod(m[1]) : -1;
}

struct Built {
  double seconds, mb;
  std::string describe;
};

Built build_body(const Scene& s, const BodySpec& b, int repeat) {
  std::vector<double> t;
  Built out{};
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = Clock::now();
    const auto shape = make_body_shape(s, b, 0.1 * min_radius(s));
    t.push_back(seconds_since(t0));
    out.describe = shape->describe();
  }
  out.seconds = median(t);
  out.mb = described_mb(out.describe);
  return out;
}

// The queries of the static tube's annulus probe (AnnulusProbe::region_volume:
// a grid of thickness / 20 over the body's box grown by the thickness, within
// the domain) and of its residence probe (every particle: here points spread
// over the domain outside the tube), against the body shape of the scene.
void probe_queries(const Scene& s, const BodySpec& b, int repeat) {
  double thickness = 0;
  for (const auto& p : s.probes)
    if ((p.kind == ProbeKind::AnnulusVoidFraction || p.kind == ProbeKind::ResidenceIndex) && p.body == b.name)
      thickness = std::max(thickness, p.thickness);
  if (!(thickness > 0)) return;
  const auto shape = make_body_shape(s, b, 0.1 * min_radius(s));
  const auto exact = make_stl_shape(b.surface, 1.0);
  const auto* grid = dynamic_cast<const DistanceGrid*>(shape.get());
  const Vec<3> lo = exact->lower(), hi = exact->upper();
  const double h = thickness / 20;
  std::vector<Vec<3>> annulus, particles;
  for (double x = lo[0] - thickness + h / 2; x < hi[0] + thickness; x += h)
    for (double y = lo[1] - thickness + h / 2; y < hi[1] + thickness; y += h) annulus.push_back({{x, y, 0}});
  std::mt19937_64 rng(5);
  while (particles.size() < 10000) {
    const Vec<3> x{{std::uniform_real_distribution<double>(s.lower[0], s.upper[0])(rng) - b.position[0],
                    std::uniform_real_distribution<double>(s.lower[1], s.upper[1])(rng) - b.position[1], 0}};
    if (exact->distance(x, nullptr) > 0) particles.push_back(x);
  }
  for (const auto& [name, pts] : {std::pair{"annulus cells", &annulus}, std::pair{"residence particles", &particles}}) {
    std::size_t interpolated = 0, flips = 0;
    double worst = 0;
    for (const Vec<3>& x : *pts) {
      double d;
      if (grid && grid->lookup(x, &d, nullptr) == DistanceGrid::Lookup::interpolated) ++interpolated;
      const double dg = shape->distance(x, nullptr), de = exact->distance(x, nullptr);
      worst = std::max(worst, std::abs(dg - de));
      flips += (dg >= 0 && dg <= thickness) != (de >= 0 && de <= thickness);
    }
    std::vector<double> t;
    for (int r = 0; r < repeat; ++r) {
      const auto t0 = Clock::now();
      volatile double sink = 0;
      for (const Vec<3>& x : *pts) sink = sink + shape->distance(x, nullptr);
      t.push_back(seconds_since(t0));
    }
    std::printf("  %-20s %7zu queries: %5.1f %% interpolated, %8.3f ms a sweep (%6.0f ns a query); "
                "max |grid - exact| %.3e m, %zu of them change side of the annulus\n",
                name, pts->size(), 100.0 * interpolated / pts->size(), 1e3 * median(t), 1e9 * median(t) / pts->size(),
                worst, flips);
  }
}

double quick_setup(const std::string& ibdem, const std::string& scene, int repeat) {
  std::vector<double> t;
  for (int r = 0; r < repeat; ++r) {
    const std::string out = "/tmp/ibdem-geometry-bench-" + std::to_string(getpid());
    const std::string cmd = "cd /tmp && rm -rf " + out + " && " + ibdem + " run " + scene + " --out " + out +
                            " --threads 1 > " + out + ".log 2>&1";
    if (std::system(cmd.c_str()) != 0) {
      std::fprintf(stderr, "failed: %s (see %s.log)\n", cmd.c_str(), out.c_str());
      return -1;
    }
    std::ifstream f(out + "/report.json");
    std::stringstream ss;
    ss << f.rdbuf();
    std::smatch m;
    const std::string text = ss.str();
    if (std::regex_search(text, m, std::regex("\"setup\"\\s*:\\s*([0-9.eE+-]+)"))) t.push_back(std::stod(m[1]));
    std::system(("rm -rf " + out + " " + out + ".log").c_str());
  }
  return median(t);
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  int repeat = 3, points = 20000;
  bool run = true, exact_only = false;
  std::string source = IBDEM_SOURCE_DIR, ibdem = IBDEM_BINARY;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--points") && i + 1 < argc) points = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--no-run")) run = false;
    else if (!std::strcmp(argv[i], "--exact-only")) exact_only = true;
    else if (!std::strcmp(argv[i], "--ibdem") && i + 1 < argc) ibdem = argv[++i];
    else if (!std::strcmp(argv[i], "--source") && i + 1 < argc) source = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--repeat N] [--points N] [--no-run] [--exact-only] [--ibdem PATH] [--source DIR]\n", argv[0]);
      return 2;
    }
  }
  std::printf("ibdem geometry bench: medians of %d, %d OpenMP threads\n", repeat, omp_get_max_threads());

  std::printf("\nexact signed distance + normal, %d random points within 0.1 mm of the surface:\n", points);
  for (const char* f : {"geometry/tube_d5mm.stl", "geometry/pipe_d6mm.stl"}) {
    const auto shape = make_stl_shape(source + "/" + f, 1.0);
    for (bool plane : {false, true}) {
      const auto pts = points_near(*shape, 1e-4, points, plane, 3);
      std::printf("  %-24s %-8s %8.0f ns a query\n", f, plane ? "z = 0" : "3-D", query_ns(*shape, pts, repeat));
    }
  }

  if (exact_only) return 0;
  std::printf("\ndistance grids as the scenes build them (make_body_shape, spacing 0.1 r_min):\n");
  for (const char* f : {"scenes/pneumatic_conveying_mu005.toml", "scenes/fluidized_tube_static.toml"}) {
    const Scene s = load_scene(source + "/" + f);
    for (const BodySpec& b : s.bodies) {
      if (b.shape != ShapeKind::Surface) continue;
      const Built g = build_body(s, b, f[7] == 'p' ? std::max(1, repeat / 3) : repeat);
      std::printf("  %-40s %-6s %8.2f s %9.2f MB\n    %s\n", f, b.name.c_str(), g.seconds, g.mb, g.describe.c_str());
      if (s.dimensions == 2) probe_queries(s, b, repeat);
    }
  }

  if (run) {
    const std::string scene = source + "/scenes/quick/pneumatic_conveying_mu005_quick.toml";
    std::printf("\nquick pneumatic scene, ibdem run --threads 1: set-up %.2f s (report.json timings.setup)\n",
                quick_setup(ibdem, scene, std::max(1, repeat / 3)));
  }
  return 0;
}
