#include "ibdem/io/vtk_output.hpp"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLWriter.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "ibdem/util/error.hpp"

namespace ibdem {

namespace fs = std::filesystem;

FrameSeries::FrameSeries(std::string run_dir) : dir_(std::move(run_dir)) {
  fs::create_directories(fs::path(dir_) / "frames");
}

template <int D>
void FrameSeries::write_particles(double t, const Particles<D>& p) {
  const vtkIdType n = static_cast<vtkIdType>(p.size());
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(n);
  auto vec3 = [&](const char* name) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfComponents(3);
    a->SetNumberOfTuples(n);
    return a;
  };
  auto vel = vec3("velocity"), omega = vec3("angular_velocity");
  vtkNew<vtkDoubleArray> diam;
  diam->SetName("diameter");
  diam->SetNumberOfTuples(n);
  vtkNew<vtkIntArray> mat, band;
  mat->SetName("material");
  mat->SetNumberOfTuples(n);
  band->SetName("band");
  band->SetNumberOfTuples(n);
  vtkNew<vtkTypeInt64Array> id;
  id->SetName("id");
  id->SetNumberOfTuples(n);
  vtkNew<vtkUnstructuredGrid> grid;
  grid->Allocate(n);
  for (vtkIdType i = 0; i < n; ++i) {
    double x[3] = {0, 0, 0}, v[3] = {0, 0, 0}, w[3] = {0, 0, 0};
    for (int k = 0; k < D; ++k) {
      x[k] = p.x[i][k];
      v[k] = p.v[i][k];
    }
    if constexpr (D == 3) {
      for (int k = 0; k < 3; ++k) w[k] = p.w[i][k];
    } else {
      w[2] = p.w[i];
    }
    pts->SetPoint(i, x);
    vel->SetTuple(i, v);
    omega->SetTuple(i, w);
    diam->SetValue(i, 2 * p.radius[i]);
    mat->SetValue(i, p.material[i]);
    band->SetValue(i, p.band[i]);
    id->SetValue(i, p.id[i]);
    grid->InsertNextCell(VTK_VERTEX, 1, &i);
  }
  grid->SetPoints(pts);
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(diam), static_cast<vtkDataArray*>(vel),
                          static_cast<vtkDataArray*>(omega), static_cast<vtkDataArray*>(mat),
                          static_cast<vtkDataArray*>(band), static_cast<vtkDataArray*>(id)})
    grid->GetPointData()->AddArray(a);
  vtkNew<vtkXMLUnstructuredGridWriter> wr;
  wr->SetInputData(grid);
  add_frame(wr, t, "particles", 0, particle_frames_++);
}

template <int D>
void FrameSeries::write_gas(double t, const GasSolver<D>& gas) {
  const auto& g = gas.grid();
  vtkNew<vtkImageData> img;
  int dims[3] = {1, 1, 1};
  double spacing[3] = {1, 1, g.depth}, origin[3] = {0, 0, 0};
  for (int a = 0; a < D; ++a) {
    dims[a] = g.n[a] + 1;
    spacing[a] = g.h[a];
    origin[a] = g.lower[a];
  }
  img->SetDimensions(dims);
  img->SetSpacing(spacing);
  img->SetOrigin(origin);
  const auto cells = gas.interior_cells();  // storage order = VTK's x-fastest order
  const vtkIdType n = static_cast<vtkIdType>(cells.size());
  auto scalar = [&](const char* name, const std::vector<double>* f) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(n);
    for (vtkIdType k = 0; k < n; ++k) a->SetValue(k, f ? (*f)[cells[k]] : 0.0);
    img->GetCellData()->AddArray(a);
  };
  scalar("void_fraction", &gas.void_fraction());
  scalar("alpha", nullptr);  // no immersed bodies yet
  scalar("pressure", &gas.pressure());
  scalar("density", &gas.density());
  vtkNew<vtkDoubleArray> vel;
  vel->SetName("velocity");
  vel->SetNumberOfComponents(3);
  vel->SetNumberOfTuples(n);
  for (vtkIdType k = 0; k < n; ++k) {
    double u[3] = {0, 0, 0};
    for (int a = 0; a < D; ++a)
      u[a] = 0.5 * (gas.velocity(a)[cells[k]] + gas.velocity(a)[cells[k] + g.stride[a]]);
    vel->SetTuple(k, u);
  }
  img->GetCellData()->AddArray(vel);
  vtkNew<vtkXMLImageDataWriter> wr;
  wr->SetInputData(img);
  add_frame(wr, t, "gas", 1, gas_frames_++);
}

void FrameSeries::add_frame(vtkXMLWriter* wr, double t, const std::string& group, int part, std::size_t k) {
  char name[96];
  std::snprintf(name, sizeof name, "frames/%s_%06zu.%s", group.c_str(), k, wr->GetDefaultFileExtension());
  wr->SetFileName((fs::path(dir_) / name).c_str());
  wr->SetDataModeToAppended();
  wr->SetCompressorTypeToZLib();
  if (wr->Write() != 1) throw RunError((fs::path(dir_) / name).string() + ": cannot write the VTK frame");
  entries_.push_back({t, group, part, name});
  write_pvd();
}

void FrameSeries::write_pvd() const {
  const fs::path path = fs::path(dir_) / "series.pvd", tmp = fs::path(dir_) / "series.pvd.tmp";
  {
    std::ofstream o(tmp);
    o.precision(12);
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
    for (const auto& e : entries_)
      o << "    <DataSet timestep=\"" << e.t << "\" group=\"" << e.group << "\" part=\"" << e.part << "\" file=\""
        << e.file << "\"/>\n";
    o << "  </Collection>\n</VTKFile>\n";
    if (!o) throw RunError(tmp.string() + ": cannot write the series");
  }
  fs::rename(tmp, path);
}

template void FrameSeries::write_particles<2>(double, const Particles<2>&);
template void FrameSeries::write_particles<3>(double, const Particles<3>&);
template void FrameSeries::write_gas<2>(double, const GasSolver<2>&);
template void FrameSeries::write_gas<3>(double, const GasSolver<3>&);

}  // namespace ibdem
