// Particle, gas and body frames read back with VTK's XML readers (the
// ones ParaView uses): array names, sizes and values round-trip; series.pvd
// lists the times and names its blocks; every frame is inline binary (no
// <AppendedData> section, which Debian 12's ParaView 5.11 cannot parse:
// docs/outputs.md) and carries its time as TimeValue field data.
#include <vtkCellData.h>
#include <vtkFieldData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkXMLImageDataReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gas_fixture.hpp"
#include "ibdem/geometry/solid_shape.hpp"
#include "ibdem/io/vtk_output.hpp"

using namespace ibdem;
namespace fs = std::filesystem;

namespace {

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every DataArray of the file written inline as base64 binary; no appended
// section (the layout Debian 12's stock ParaView can read).
void require_inline_binary(const fs::path& p) {
  INFO(p.string());
  const std::string t = text_of(p);
  REQUIRE(t.find("<VTKFile") != std::string::npos);
  CHECK(t.find("<AppendedData") == std::string::npos);
  CHECK(t.find("format=\"appended\"") == std::string::npos);
  std::size_t arrays = 0, binary = 0;
  for (std::size_t at = t.find("<DataArray"); at != std::string::npos; at = t.find("<DataArray", at + 1)) {
    ++arrays;
    const std::string tag = t.substr(at, t.find('>', at) - at);
    binary += tag.find("format=\"binary\"") != std::string::npos;
  }
  CHECK(arrays > 0);
  CHECK(binary == arrays);
  CHECK(t.find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos);
}

double time_value(vtkDataObject* d) {
  vtkDataArray* a = d->GetFieldData()->GetArray("TimeValue");
  REQUIRE(a != nullptr);
  REQUIRE(a->GetNumberOfTuples() == 1);
  return a->GetTuple1(0);
}

}  // namespace

TEST_CASE("particle .vtu frames round-trip through vtkXMLUnstructuredGridReader", "[unit][io]") {
  fs::remove_all("vtk_output");
  Particles<2> p;
  for (int i = 0; i < 50; ++i)
    p.add({{1e-4 * i, 2e-4 * i}}, {{0.1 * i, -0.2 * i}}, 3.0 * i, 5e-5 + 1e-7 * i, 2500, i % 2, 49 - i);
  for (int i = 0; i < 50; ++i) p.band[i] = i / 10;
  FrameLabels labels;
  labels.materials = {"glass", "bronze"};
  FrameSeries series("vtk_output", labels);
  series.write_particles(0.0, p);
  std::vector<Vec<2>> fc(50);
  std::vector<int> z(50);
  for (int i = 0; i < 50; ++i) {
    fc[i] = {{1e-6 * i, -2e-6 * i}};
    z[i] = i % 7;
  }
  series.write_particles(0.5e-3, p, ParticleExtras<2>{&fc, &z});
  require_inline_binary("vtk_output/frames/particles_000000.vtu");
  require_inline_binary("vtk_output/frames/particles_000001.vtu");

  vtkNew<vtkXMLUnstructuredGridReader> r;
  r->SetFileName("vtk_output/frames/particles_000001.vtu");
  r->Update();
  vtkUnstructuredGrid* g = r->GetOutput();
  REQUIRE(g->GetNumberOfPoints() == 50);
  vtkPointData* pd = g->GetPointData();
  for (const char* name : {"diameter", "velocity", "angular_velocity", "material", "band", "id"})
    REQUIRE(pd->GetArray(name) != nullptr);
  CHECK(pd->GetArray("velocity")->GetNumberOfComponents() == 3);
  for (int i = 0; i < 50; ++i) {
    double x[3];
    g->GetPoint(i, x);
    CHECK(x[0] == 1e-4 * i);
    CHECK(x[1] == 2e-4 * i);
    CHECK(x[2] == 0.0);
    CHECK(pd->GetArray("diameter")->GetTuple1(i) == 2 * (5e-5 + 1e-7 * i));
    CHECK(pd->GetArray("velocity")->GetComponent(i, 1) == -0.2 * i);
    CHECK(pd->GetArray("angular_velocity")->GetComponent(i, 2) == 3.0 * i);
    CHECK(pd->GetArray("material")->GetTuple1(i) == i % 2);
    CHECK(pd->GetArray("band")->GetTuple1(i) == i / 10);
    CHECK(pd->GetArray("id")->GetTuple1(i) == 49 - i);
    CHECK(pd->GetArray("contact_force")->GetComponent(i, 1) == -2e-6 * i);
    CHECK(pd->GetArray("contact_force")->GetComponent(i, 2) == 0.0);
    CHECK(pd->GetArray("coordination_number")->GetTuple1(i) == i % 7);
  }
  auto* names = vtkStringArray::SafeDownCast(pd->GetAbstractArray("material_name"));
  REQUIRE(names != nullptr);
  REQUIRE(names->GetNumberOfValues() == 50);
  for (int i = 0; i < 50; ++i) CHECK(names->GetValue(i) == (i % 2 ? "bronze" : "glass"));
  CHECK(time_value(g) == 0.5e-3);
  // Without [output] fields the optional arrays are absent.
  vtkNew<vtkXMLUnstructuredGridReader> r0;
  r0->SetFileName("vtk_output/frames/particles_000000.vtu");
  r0->Update();
  CHECK(r0->GetOutput()->GetPointData()->GetArray("contact_force") == nullptr);
  CHECK(r0->GetOutput()->GetPointData()->GetArray("coordination_number") == nullptr);
  CHECK(time_value(r0->GetOutput()) == 0.0);
  std::ifstream in("vtk_output/series.pvd");
  std::stringstream s;
  s << in.rdbuf();
  CHECK(s.str().find("timestep=\"0\"") != std::string::npos);
  CHECK(s.str().find("timestep=\"0.0005\"") != std::string::npos);
  CHECK(s.str().find("frames/particles_000001.vtu") != std::string::npos);
}

// 3-D frames hand VTK the particles' own arrays (positions, velocities,
// spins, ids, materials, bands: no copy); they must read back as written.
TEST_CASE("3-D particle .vtu frames, written from the particles' own arrays, round-trip", "[unit][io]") {
  fs::remove_all("vtk_output_3d");
  Particles<3> p;
  for (int i = 0; i < 40; ++i)
    p.add({{1e-4 * i, 2e-4 * i, -3e-4 * i}}, {{0.1 * i, -0.2 * i, 0.3 * i}}, {{1.0 * i, 2.0 * i, -4.0 * i}},
          5e-5 + 1e-7 * i, 2500, i % 2, 1000 + i);
  for (int i = 0; i < 40; ++i) p.band[i] = i / 10;
  FrameLabels labels;
  labels.materials = {"glass", "bronze"};
  FrameSeries series("vtk_output_3d", labels);
  series.write_particles(0.0, p);
  vtkNew<vtkXMLUnstructuredGridReader> r;
  r->SetFileName("vtk_output_3d/frames/particles_000000.vtu");
  r->Update();
  vtkUnstructuredGrid* g = r->GetOutput();
  REQUIRE(g->GetNumberOfPoints() == 40);
  REQUIRE(g->GetNumberOfCells() == 40);
  vtkPointData* pd = g->GetPointData();
  for (int i = 0; i < 40; ++i) {
    double x[3];
    g->GetPoint(i, x);
    for (int k = 0; k < 3; ++k) {
      CHECK(x[k] == p.x[i][k]);
      CHECK(pd->GetArray("velocity")->GetComponent(i, k) == p.v[i][k]);
      CHECK(pd->GetArray("angular_velocity")->GetComponent(i, k) == p.w[i][k]);
    }
    CHECK(pd->GetArray("id")->GetTuple1(i) == 1000 + i);
    CHECK(pd->GetArray("material")->GetTuple1(i) == i % 2);
    CHECK(pd->GetArray("band")->GetTuple1(i) == i / 10);
    CHECK(pd->GetArray("diameter")->GetTuple1(i) == 2 * p.radius[i]);
  }
  // The particles are untouched by the write.
  CHECK(p.x[7][2] == -3e-4 * 7);
  CHECK(p.id[39] == 1039);
}

TEST_CASE("gas .vti frames round-trip through vtkXMLImageDataReader", "[unit][io]") {
  fs::remove_all("vtk_gas");
  // A column with inflow: velocity, pressure and void fraction all vary.
  test::GasBox<2> b;
  b.n = {3, 5};
  b.lo = {0, 0};
  b.hi = {0.003, 0.005};
  b.periodic = {true, false};
  b.bc[2].type = GasFace::MassInflow;
  b.bc[2].velocity = 0.1;
  b.bc[3].type = GasFace::Outflow;
  b.s.gravity = {0, -9.81, 0};
  b.s.dt = 1e-5;
  GasSolver<2> g(b.grid(), b.s, b.bc);
  std::vector<double> eps(g.grid().total, 1.0);
  for (std::size_t c : g.interior_cells()) eps[c] = 0.5 + 0.05 * g.grid().coords(c)[1];
  g.initialize(eps);
  for (int k = 0; k < 20; ++k) g.step({&eps});
  FrameSeries series("vtk_gas");
  series.write_gas(1e-3, g);
  require_inline_binary("vtk_gas/frames/gas_000000.vti");

  vtkNew<vtkXMLImageDataReader> r;
  r->SetFileName("vtk_gas/frames/gas_000000.vti");
  r->Update();
  vtkImageData* img = r->GetOutput();
  REQUIRE(img->GetNumberOfCells() == 15);
  auto* cd = img->GetCellData();
  for (const char* name : {"void_fraction", "alpha", "pressure", "density", "velocity"}) REQUIRE(cd->GetArray(name));
  const auto& gr = g.grid();
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 3; ++i) {
      const vtkIdType k = i + 3 * j;  // VTK cell order: x fastest
      const std::size_t c = gr.index({i, j});
      CHECK(cd->GetArray("pressure")->GetTuple1(k) == g.pressure()[c]);
      CHECK(cd->GetArray("void_fraction")->GetTuple1(k) == g.void_fraction()[c]);
      const double uy = 0.5 * (g.velocity(1)[c] + g.velocity(1)[c + gr.stride[1]]);
      CHECK(cd->GetArray("velocity")->GetTuple(k)[1] == uy);
    }
  double bounds[6];
  img->GetBounds(bounds);
  CHECK(bounds[1] == Approx(0.003));
  CHECK(bounds[3] == Approx(0.005));
  CHECK(time_value(img) == 1e-3);
  std::ifstream pvd("vtk_gas/series.pvd");
  std::stringstream ss;
  ss << pvd.rdbuf();
  CHECK(ss.str().find("group=\"gas\" part=\"1\" name=\"gas\" file=\"frames/gas_000000.vti\"") != std::string::npos);
}

TEST_CASE("body .vtp frames are cut at the domain, named, and series.pvd names its blocks", "[unit][io]") {
  fs::remove_all("vtk_bodies");
  // A pipe (an inverted cylinder along x, 10 mm long) through a 6 mm box:
  // its surface reaches 2 mm past each x face of the domain.
  std::vector<RigidBody<3>> bodies;
  bodies.emplace_back("pipe", std::shared_ptr<const SolidShape>(make_inverted(make_cylinder(1.5e-3, {{1, 0, 0}}, 10e-3))),
                      BodyMotion{}, 1, Vec<3>{{3e-3, 2e-3, 2e-3}}, 1.0);
  FrameLabels labels;
  labels.materials = {"glass", "steel"};
  labels.lower = {0, 0, 0};
  labels.upper = {6e-3, 4e-3, 4e-3};
  labels.clip_bodies = true;
  FrameSeries series("vtk_bodies", labels);
  Particles<3> p;
  p.add({{1e-3, 2e-3, 2e-3}}, Vec<3>::zero(), spin_zero<3>(), 1e-4, 2500, 0, 0);
  series.write_particles(0.25, p);
  series.write_bodies(0.25, bodies);
  require_inline_binary("vtk_bodies/frames/bodies_000000.vtp");

  vtkNew<vtkXMLPolyDataReader> r;
  r->SetFileName("vtk_bodies/frames/bodies_000000.vtp");
  r->Update();
  vtkPolyData* poly = r->GetOutput();
  REQUIRE(poly->GetNumberOfPolys() > 0);
  double b[6];
  poly->GetBounds(b);
  CHECK(b[0] >= -1e-12);
  CHECK(b[1] <= 6e-3 + 1e-12);
  CHECK(b[1] > 6e-3 - 1e-9);  // cut at the face, not short of it
  CHECK(b[2] == Approx(0.5e-3).margin(1e-4));  // the pipe's own radius across
  auto* bn = vtkStringArray::SafeDownCast(poly->GetPointData()->GetAbstractArray("body_name"));
  auto* mn = vtkStringArray::SafeDownCast(poly->GetPointData()->GetAbstractArray("material_name"));
  REQUIRE(bn != nullptr);
  REQUIRE(mn != nullptr);
  CHECK(bn->GetValue(0) == "pipe");
  CHECK(mn->GetValue(poly->GetNumberOfPoints() - 1) == "steel");
  CHECK(time_value(poly) == 0.25);

  // ParaView's PVD reader names each part's block from the DataSet's name
  // attribute (checked in Debian 12's ParaView 5.11: scripts/paraview-check.sh).
  const std::string pvd = text_of("vtk_bodies/series.pvd");
  CHECK(pvd.find("group=\"particles\" part=\"0\" name=\"particles\"") != std::string::npos);
  CHECK(pvd.find("group=\"bodies\" part=\"2\" name=\"bodies\" file=\"frames/bodies_000000.vtp\"") != std::string::npos);
}
