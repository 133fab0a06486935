// STL import: ASCII and binary, units, the repair pipeline, real files from
// elsewhere (tests/data/geometry/README.md), and a message of its own for
// each kind of bad file, through the library and through `ibdem geometry`.
#include <catch2/catch.hpp>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ibdem/geometry/distance_grid.hpp"
#include "ibdem/geometry/mesh_shape.hpp"
#include "ibdem/geometry/stl_surface.hpp"
#include "ibdem/util/error.hpp"
#include "ibdem_command.hpp"

namespace fs = std::filesystem;
using namespace ibdem;

namespace {

const std::string kData = std::string(IBDEM_TEST_DATA) + "/data/geometry/";
const std::string kGeometry = std::string(IBDEM_SOURCE_DIR) + "/geometry/";

std::string write_file(const std::string& name, const std::string& text) {
  fs::create_directories("stl_import");
  const std::string path = "stl_import/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// The InputError message of loading PATH as an immersed body's surface.
std::string load_error(const std::string& path) {
  try {
    load_stl_surface(path, 1e-3);
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("no InputError for " << path);
  return {};
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A closed, manifold surface of one piece without self-intersections, all
// TRIANGLES of the file kept.
void check_clean(const SurfaceReport& r, std::size_t triangles) {
  INFO(r.file);
  CHECK(r.usable());
  CHECK(r.triangles_read == triangles);
  CHECK(r.triangles == triangles);
  CHECK(r.border_edges == 0);
  CHECK(r.non_manifold_edges == 0);
  CHECK(r.non_manifold_vertices == 0);
  CHECK(r.self_intersections == 0);
  CHECK(r.components == 1);
}

// Properties of the cube 0..10 mm of cube_*.stl, read with scale 1e-3.
void check_cube(const SurfaceReport& r) {
  check_clean(r, 12);
  INFO(r.file);
  CHECK(r.vertices == 8);
  CHECK(r.duplicate_vertices_merged == 28);
  // The corners are integers in mm, so every sum below is exact to
  // round-off: 1e-12 relative.
  CHECK(r.mass.volume == Approx(1e-6).epsilon(1e-12));
  CHECK(r.area == Approx(6e-4).epsilon(1e-12));
  for (int k = 0; k < 3; ++k) {
    CHECK(r.lower[k] == 0.0);
    CHECK(r.upper[k] == Approx(0.01).epsilon(1e-15));
    CHECK(r.mass.centroid[k] == Approx(0.005).epsilon(1e-12));
  }
  const double i = 1e-6 * (2 * 1e-4) / 12;  // m (a^2 + b^2) / 12 at unit density
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) CHECK(r.mass.inertia[3 * a + b] == Approx(a == b ? i : 0.0).margin(1e-12 * i));
}

}  // namespace

TEST_CASE("ASCII, binary and binary with a 'solid' header read the same cube", "[stl]") {
  const SurfaceReport a = inspect_stl(kData + "cube_ascii.stl", 1e-3);
  const SurfaceReport b = inspect_stl(kData + "cube_binary.stl", 1e-3);
  const SurfaceReport c = inspect_stl(kData + "cube_binary_solid_header.stl", 1e-3);
  CHECK(a.format == "ASCII");
  CHECK(b.format == "binary");
  CHECK(c.format == "binary");  // begins with "solid", but its size is 84 + 50 x 12
  for (const auto* r : {&a, &b, &c}) check_cube(*r);
  TriangleSurface sa, sb;
  inspect_stl(kData + "cube_ascii.stl", 1e-3, &sa);
  inspect_stl(kData + "cube_binary.stl", 1e-3, &sb);
  REQUIRE(sa.vertices.size() == sb.vertices.size());
  for (std::size_t v = 0; v < sa.vertices.size(); ++v)
    for (int k = 0; k < 3; ++k) CHECK(sa.vertices[v][k] == sb.vertices[v][k]);
  CHECK(sa.triangles == sb.triangles);
}

TEST_CASE("Units: mm scales lengths by 1e-3", "[stl]") {
  const SurfaceReport m = inspect_stl(kData + "cube_binary.stl", stl_unit_scale("m", "test"));
  const SurfaceReport mm = inspect_stl(kData + "cube_binary.stl", stl_unit_scale("mm", "test"));
  CHECK(m.upper[0] == 10.0);
  CHECK(mm.upper[0] == Approx(0.01).epsilon(1e-15));
  CHECK(m.mass.volume == Approx(1e3).epsilon(1e-12));
  CHECK(mm.mass.volume == Approx(1e-6).epsilon(1e-12));
  CHECK(mm.mass.inertia[0] == Approx(1e-15 * m.mass.inertia[0]).epsilon(1e-12));  // length^5
  CHECK_THROWS_WITH(stl_unit_scale("inch", "--units"), Catch::Contains("--units") && Catch::Contains("m or mm"));
  CHECK_THROWS_AS(inspect_stl(kData + "cube_binary.stl", -1.0), InputError);
}

TEST_CASE("Repairs: orientation, degenerate and duplicate triangles", "[stl]") {
  const SurfaceReport inward = inspect_stl(kData + "cube_inward.stl", 1e-3);
  check_cube(inward);
  CHECK(inward.faces_reoriented == 12);
  CHECK(inward.reoriented());
  const SurfaceReport one = inspect_stl(kData + "cube_one_face_flipped.stl", 1e-3);
  check_cube(one);
  CHECK(one.faces_reoriented == 2);
  CHECK(!inspect_stl(kData + "cube_binary.stl", 1e-3).reoriented());

  // A zero-area sliver closing a split edge, a triangle with a repeated
  // vertex and a duplicate: a closed cube after the repair.
  const SurfaceReport r = inspect_stl(kData + "cube_repairable.stl", 1e-3);
  CHECK(r.usable());
  CHECK(r.triangles_read == 16);
  CHECK(r.degenerate_faces_dropped == 2);
  CHECK(r.duplicate_faces_dropped == 1);
  CHECK(r.border_edges == 0);
  CHECK(r.mass.volume == Approx(1e-6).epsilon(1e-12));
  CHECK(r.area == Approx(6e-4).epsilon(1e-12));
}

TEST_CASE("Files from elsewhere (numpy-stl test data): what the pipeline finds", "[stl]") {
  // Volumes as stored in /work/shared/geometry-samples/README.md (6 digits),
  // in mm^3; read as mm. All three turn out closed, manifold, without
  // self-intersections, consistently outward: usable as they are.
  struct Sample {
    const char* file;
    const char* format;
    std::size_t triangles;
    double volume_mm3;
    double x_max, z_max;  // bounding box, mm
  };
  const Sample samples[] = {{"HalfDonut_ascii.stl", "ASCII", 288, 2.34315, 3.0, 3.0},
                            {"Moon_binary.stl", "binary", 116, 0.888723, 1.62841, 3.0},
                            {"Star_binary_empty_header.stl", "binary", 68, 1.4166, 2.59808, 3.0}};
  for (const Sample& s : samples) {
    const SurfaceReport r = inspect_stl(kData + s.file, 1e-3);
    check_clean(r, s.triangles);
    INFO(s.file);
    CHECK(r.format == s.format);
    CHECK(r.faces_reoriented == 0);
    CHECK(r.degenerate_faces_dropped == 0);
    CHECK(r.mass.volume == Approx(s.volume_mm3 * 1e-9).epsilon(1e-5));  // the README's 6 digits
    CHECK(r.upper[0] == Approx(s.x_max * 1e-3).epsilon(1e-5));
    CHECK(r.upper[2] == Approx(s.z_max * 1e-3).epsilon(1e-5));
    CHECK(r.upper[1] <= 0.5e-3 * (1 + 1e-6));  // thin slabs: y 0..0.35 or 0..0.5 mm
  }
}

TEST_CASE("Each kind of bad file has its own message, naming the file", "[stl]") {
  const std::string missing = kData + "no_such_file.stl";
  CHECK_THAT(load_error(missing), Catch::Contains(missing) && Catch::Contains("cannot open"));
  const std::string empty = write_file("empty.stl", "");
  CHECK_THAT(load_error(empty), Catch::Contains(empty) && Catch::Contains("empty"));
  const std::string truncated = kData + "truncated.stl";
  CHECK_THAT(load_error(truncated), Catch::Contains(truncated) && Catch::Contains("truncated binary STL") &&
                                        Catch::Contains("12 triangles") && Catch::Contains("351 bytes"));
  const std::string ascii_cut =
      write_file("cut.stl", "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1");
  CHECK_THAT(load_error(ascii_cut), Catch::Contains(ascii_cut) && Catch::Contains("line 6") &&
                                        Catch::Contains("truncated"));
  const std::string ascii_bad = write_file("bad.stl", "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 zero\n");
  CHECK_THAT(load_error(ascii_bad), Catch::Contains(ascii_bad) && Catch::Contains("line 4") &&
                                        Catch::Contains("'zero'"));
  const std::string open = kData + "cube_open.stl";
  CHECK_THAT(load_error(open), Catch::Contains(open) && Catch::Contains("not closed") &&
                                   Catch::Contains("4 border edges") && Catch::Contains("one at (") &&
                                   Catch::Contains("needs a closed surface"));
  const std::string crossing = kData + "two_boxes_overlapping.stl";
  CHECK_THAT(load_error(crossing), Catch::Contains(crossing) && Catch::Contains("intersects itself") &&
                                       Catch::Contains("pairs of triangles cross, one near ("));
  const SurfaceReport r = inspect_stl(crossing, 1e-3);
  CHECK(r.self_intersections > 0);
  CHECK(r.components == 2);
  CHECK(r.border_edges == 0);
  CHECK_THROWS_WITH(make_stl_shape(open, 1e-3), Catch::Contains("not closed"));
}

TEST_CASE("The shape of an STL file", "[stl]") {
  const auto cube = make_stl_shape(kData + "cube_binary.stl", 1e-3);
  CHECK(cube->describe() == "STL " + kData + "cube_binary.stl, 12 triangles");
  Vec<3> n;
  CHECK(cube->distance({{0.005, 0.005, 0.005}}, &n) == Approx(-0.005).epsilon(1e-12));
  CHECK(cube->distance({{0.005, 0.005, 0.013}}, &n) == Approx(0.003).epsilon(1e-12));
  CHECK(n[2] == Approx(1.0).epsilon(1e-12));
  CHECK(cube->distance({{0.005, 0.005, 0.009}}, &n) == Approx(-0.001).epsilon(1e-12));
  CHECK(n[2] == Approx(1.0).epsilon(1e-12));  // outward, also from inside
  CHECK(cube->mass_properties().volume == Approx(1e-6).epsilon(1e-12));
  std::vector<Vec<3>> points;
  std::vector<std::array<int, 3>> triangles;
  cube->surface_mesh(points, triangles);  // for display: the repaired surface
  CHECK(points.size() == 8);
  CHECK(triangles.size() == 12);
  // A distance grid answers for its shape in everything but the distance.
  const std::shared_ptr<const SolidShape> exact = make_stl_shape(kData + "cube_binary.stl", 1e-3);
  const auto grid = make_distance_grid(exact, 5e-4, 2e-3, 3);
  CHECK(grid->bounded());
  CHECK(grid->mass_properties().volume == exact->mass_properties().volume);
  grid->surface_mesh(points, triangles);
  CHECK(triangles.size() == 12);
  CHECK(!make_distance_grid(make_inverted(make_box({{1e-3, 1e-3, 1e-3}})), 1e-4, 4e-4, 3)->bounded());
  CHECK_THAT(grid->describe(), Catch::Contains("distance grid, spacing 0.0005 m") &&
                                   Catch::Contains("over STL " + kData + "cube_binary.stl, 12 triangles"));
}

TEST_CASE("ibdem geometry: exit 0 for a usable surface, 2 with the message otherwise", "[stl][cli]") {
  const CommandResult tube = run_ibdem("geometry " + kGeometry + "tube_d5mm.stl");
  INFO(tube.out);
  CHECK(tube.code == 0);
  CHECK(contains(tube.out, "triangles read       1024"));
  CHECK(contains(tube.out, "enclosed volume"));
  CHECK(contains(tube.out, "inertia"));
  CHECK(contains(tube.out, "usable as an immersed body"));
  const CommandResult cube = run_ibdem("geometry " + kData + "cube_ascii.stl --units mm");
  CHECK(cube.code == 0);
  CHECK(contains(cube.out, "1e-06 m^3"));
  // The box in metres and in the file's millimetres; no units warning.
  CHECK(contains(cube.out, "(0, 0, 0) .. (0.01, 0.01, 0.01) m\n"));
  CHECK(contains(cube.out, "(0, 0, 0) .. (10, 10, 10) mm (the file's units)"));
  CHECK_FALSE(contains(cube.out, "warning"));
  // The same file read in metres: a 10 m part, likely millimetres.
  const CommandResult metres = run_ibdem("geometry " + kData + "cube_ascii.stl");
  INFO(metres.out);
  CHECK(metres.code == 0);
  CHECK(contains(metres.out, "warning: read in metres the part spans 10 m"));
  CHECK(contains(metres.out, "--units mm"));
  struct Bad {
    std::string file;
    const char* words;
  };
  const Bad bad[] = {{kData + "no_such_file.stl", "cannot open"},
                     {kData + "truncated.stl", "truncated binary STL"},
                     {kData + "cube_open.stl", "not closed"},
                     {kData + "two_boxes_overlapping.stl", "intersects itself"}};
  for (const Bad& b : bad) {
    const CommandResult r = run_ibdem("geometry " + b.file + " --units mm");
    INFO(r.out);
    CHECK(r.code == 2);
    CHECK(contains(r.out, "ibdem: error: " + b.file));
    CHECK(contains(r.out, b.words));
  }
  const CommandResult units = run_ibdem("geometry " + kData + "cube_ascii.stl --units inch");
  CHECK(units.code == 2);
  CHECK(contains(units.out, "expected m or mm"));
  CHECK(run_ibdem("geometry").code == 2);
}

TEST_CASE("Small holes are filled and local self-intersections removed, with where and how much", "[stl]") {
  // Two adjacent triangles missing from a 1280-triangle sphere (r 10 mm):
  // a hole of four edges, filled by two triangles; the patch guesses a
  // volume of the order of its sagitta times its area (~1e-7 of the sphere).
  const SurfaceReport holed = inspect_stl(kData + "sphere_holed.stl", 1e-3);
  INFO((holed.notes.empty() ? std::string() : holed.notes.back()));
  CHECK(holed.usable());
  CHECK(holed.holes_filled == 1);
  CHECK(holed.border_edges == 0);
  CHECK(holed.repair_volume_change < 1e-3);
  REQUIRE(holed.repair_locations.size() == 1);
  CHECK(std::hypot(holed.repair_locations[0][0], holed.repair_locations[0][1], holed.repair_locations[0][2]) ==
        Approx(0.01).epsilon(0.01));  // on the sphere
  CHECK(holed.triangles == 1280);
  // A whole face missing is not a small hole (1/6 of the surface): refused as before.
  CHECK(!inspect_stl(kData + "cube_open.stl", 1e-3).usable());

  // A boss (r 0.8 mm) left unmerged on the sphere: 64 crossing pairs near
  // (0, 0, 10) mm; CGAL's local repair takes them out and the volume moves
  // by less than 0.1 %.
  const SurfaceReport boss = inspect_stl(kData + "sphere_with_boss.stl", 1e-3);
  INFO((boss.notes.empty() ? std::string() : boss.notes.back()));
  for (const auto& p : boss.problems) UNSCOPED_INFO("problem: " << p);
  CHECK(boss.self_intersections == 64);
  CHECK(boss.usable());
  CHECK(boss.intersections_removed);
  CHECK(boss.repair_volume_change < 1e-3);
  CHECK(boss.repair_largest_move > 0);
  CHECK(boss.repair_largest_move < 1e-3);  // within the boss's size
  REQUIRE_FALSE(boss.repair_locations.empty());
  for (const auto& p : boss.repair_locations)
    CHECK(std::hypot(p[0], p[1], p[2] - 0.01) < 1.2e-3);  // where the two shells cross
  // Two cubes overlapping by an eighth of their volume: no local repair.
  const SurfaceReport two = inspect_stl(kData + "two_boxes_overlapping.stl", 1e-3);
  CHECK(!two.usable());
  CHECK(!two.intersections_removed);
}

TEST_CASE("ibdem geometry --repair writes the surface the bodies use", "[stl][cli]") {
  fs::create_directories("stl_import");
  const std::string out = "stl_import/holed_repaired.stl";
  fs::remove(out);
  const CommandResult r = run_ibdem("geometry " + kData + "sphere_holed.stl --units mm --repair " + out);
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK(contains(r.out, "note: repaired: 1 hole filled near ("));
  CHECK(contains(r.out, "(file units)"));
  CHECK(contains(r.out, "usable as an immersed body"));
  REQUIRE(fs::exists(out));
  // Read back: closed as written, nothing left to repair, the same size.
  const SurfaceReport back = inspect_stl(out, 1e-3);
  CHECK(back.usable());
  CHECK_FALSE(back.repaired());
  CHECK(back.triangles == 1280);
  // 1e-5: the file holds float32 coordinates (relative rounding 6e-8 each).
  CHECK(back.mass.volume == Approx(inspect_stl(kData + "sphere_holed.stl", 1e-3).mass.volume).epsilon(1e-5));
  // A surface that cannot be repaired writes nothing.
  const std::string none = "stl_import/two_boxes_repaired.stl";
  fs::remove(none);
  const CommandResult bad = run_ibdem("geometry " + kData + "two_boxes_overlapping.stl --units mm --repair " + none);
  CHECK(bad.code == 2);
  CHECK_FALSE(fs::exists(none));
}

TEST_CASE("the shipped CAD scene checks and runs: a scaled, turned part that the beads land on", "[stl][scene]") {
  const std::string scene = std::string(IBDEM_SOURCE_DIR) + "/scenes/cad_part_in_flow.toml";
  const CommandResult c = run_ibdem("check " + scene);
  INFO(c.out);
  REQUIRE(c.code == 0);
  CHECK(contains(c.out, "scaled by 2, turned -90 deg about (1, 0, 0)"));
  fs::remove_all("stl_import/cad_run");
  // 40 ms: the first beads reach the part (inserted 4 to 10 mm above it).
  const CommandResult r =
      run_ibdem("run " + scene + " --out stl_import/cad_run --quiet --threads 2 --end-time 0.04");
  INFO(r.out);
  REQUIRE(r.code == 0);
  // The part carries beads by then: a downward contact force on it.
  std::ifstream in("stl_import/cad_run/probes/part.csv");
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line)) last = line;
  const auto cols = [](const std::string& l) {
    std::vector<std::string> v;
    std::stringstream ss(l);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(c);
    return v;
  };
  const auto h = cols(header), v = cols(last);
  const auto at = std::find(h.begin(), h.end(), "force_contact_z") - h.begin();
  REQUIRE(static_cast<std::size_t>(at) < v.size());
  CHECK(std::stod(v[at]) < 0);
}
