// Particle frames read back with VTK's XML reader (the one ParaView uses):
// array names, sizes and values round-trip; series.pvd lists the times.
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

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
