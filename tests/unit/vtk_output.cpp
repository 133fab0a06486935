// Particle and gas frames read back with VTK's XML readers (the ones
// ParaView uses): array names, sizes and values round-trip; series.pvd
// lists the times.
#include <vtkCellData.h>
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
#include "ibdem/io/vtk_output.hpp"

using namespace ibdem;
namespace fs = std::filesystem;

TEST_CASE("particle .vtu frames round-trip through vtkXMLUnstructuredGridReader", "[unit][io]") {
  fs::remove_all("vtk_output");
  Particles<2> p;
  for (int i = 0; i < 50; ++i)
    p.add({{1e-4 * i, 2e-4 * i}}, {{0.1 * i, -0.2 * i}}, 3.0 * i, 5e-5 + 1e-7 * i, 2500, i % 2, 49 - i);
  for (int i = 0; i < 50; ++i) p.band[i] = i / 10;
  FrameSeries series("vtk_output");
  series.write_particles(0.0, p);
  series.write_particles(0.5e-3, p);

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
  }
  std::ifstream in("vtk_output/series.pvd");
  std::stringstream s;
  s << in.rdbuf();
  CHECK(s.str().find("timestep=\"0\"") != std::string::npos);
  CHECK(s.str().find("timestep=\"0.0005\"") != std::string::npos);
  CHECK(s.str().find("frames/particles_000001.vtu") != std::string::npos);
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
  for (int k = 0; k < 20; ++k) g.step(eps);
  FrameSeries series("vtk_gas");
  series.write_gas(1e-3, g);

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
  std::ifstream pvd("vtk_gas/series.pvd");
  std::stringstream ss;
  ss << pvd.rdbuf();
  CHECK(ss.str().find("group=\"gas\" part=\"1\" file=\"frames/gas_000000.vti\"") != std::string::npos);
}
