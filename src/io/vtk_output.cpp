#include "ibdem/io/vtk_output.hpp"

#include <vtkCellArray.h>
#include <vtkClipPolyData.h>
#include <vtkFieldData.h>
#include <vtkObject.h>
#include <vtkStringArray.h>
#include <vtkCellData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLWriter.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ibdem/util/error.hpp"

namespace ibdem {

namespace fs = std::filesystem;

namespace {

// The frame's time, as ParaView's readers expect it (field data "TimeValue").
void stamp_time(vtkDataObject* d, double t) {
  vtkNew<vtkDoubleArray> a;
  a->SetName("TimeValue");
  a->SetNumberOfTuples(1);
  a->SetValue(0, t);
  d->GetFieldData()->AddArray(a);
}

// Names per point beside an integer index array.
vtkSmartPointer<vtkStringArray> name_array(const char* name, vtkIdType n) {
  auto a = vtkSmartPointer<vtkStringArray>::New();
  a->SetName(name);
  a->SetNumberOfValues(n);
  return a;
}

}  // namespace

FrameSeries::FrameSeries(std::string run_dir, FrameLabels labels) : dir_(std::move(run_dir)), labels_(std::move(labels)) {
  // A failed write is reported once, by the RunError naming the file, not
  // also by VTK's pipeline log on the terminal.
  vtkObject::GlobalWarningDisplayOff();
  std::error_code ec;
  fs::create_directories(fs::path(dir_) / "frames", ec);
  if (ec || !fs::is_directory(fs::path(dir_) / "frames"))
    throw RunError((fs::path(dir_) / "frames").string() + ": cannot make the frames folder (" +
                   (ec ? ec.message() : std::string("a file of that name is in the way")) + ")");
}

template <int D>
void FrameSeries::write_particles(double t, const Particles<D>& p, const ParticleExtras<D>& extras) {
  const vtkIdType n = static_cast<vtkIdType>(p.size());
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  auto vec3 = [&](const char* name) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfComponents(3);
    return a;
  };
  auto vel = vec3("velocity"), omega = vec3("angular_velocity");
  vtkNew<vtkDoubleArray> diam;
  diam->SetName("diameter");
  diam->SetNumberOfTuples(n);
  vtkNew<vtkIntArray> mat, band;
  mat->SetName("material");
  band->SetName("band");
  vtkNew<vtkTypeInt64Array> id;
  id->SetName("id");
  // The particles' own arrays where VTK's layout is theirs (the writer only
  // reads them; save = 1: VTK never frees them): a 3-D frame copies 88
  // bytes per particle less (docs/parallel.md, memory). 2-D positions,
  // velocities and spins gain a zero z: copied.
  static_assert(sizeof(vtkTypeInt64) == sizeof(std::int64_t) && sizeof(int) == sizeof(std::int32_t));
  mat->SetArray(const_cast<int*>(p.material.data()), n, 1);
  band->SetArray(const_cast<int*>(p.band.data()), n, 1);
  id->SetArray(reinterpret_cast<vtkTypeInt64*>(const_cast<std::int64_t*>(p.id.data())), n, 1);
  if constexpr (D == 3) {
    vtkNew<vtkDoubleArray> x;
    x->SetNumberOfComponents(3);
    auto in_place = [n](vtkDoubleArray* a, const std::vector<Vec<3>>& v) {
      static_assert(sizeof(Vec<3>) == 3 * sizeof(double));
      a->SetArray(const_cast<double*>(reinterpret_cast<const double*>(v.data())), 3 * n, 1);
    };
    in_place(x, p.x);
    in_place(vel, p.v);
    in_place(omega, p.w);
    pts->SetData(x);
  } else {
    pts->SetNumberOfPoints(n);
    vel->SetNumberOfTuples(n);
    omega->SetNumberOfTuples(n);
  }
  auto mat_name = name_array("material_name", n);
  vtkSmartPointer<vtkDoubleArray> fc;
  vtkSmartPointer<vtkIntArray> coord;
  if (extras.contact_force) {
    fc = vtkSmartPointer<vtkDoubleArray>::New();
    fc->SetName("contact_force");
    fc->SetNumberOfComponents(3);
    fc->SetNumberOfTuples(n);
  }
  if (extras.coordination) {
    coord = vtkSmartPointer<vtkIntArray>::New();
    coord->SetName("coordination_number");
    coord->SetNumberOfTuples(n);
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->Allocate(n);
  for (vtkIdType i = 0; i < n; ++i) {
    if constexpr (D == 2) {
      const double x[3] = {p.x[i][0], p.x[i][1], 0}, v[3] = {p.v[i][0], p.v[i][1], 0}, w[3] = {0, 0, p.w[i]};
      pts->SetPoint(i, x);
      vel->SetTuple(i, v);
      omega->SetTuple(i, w);
    }
    diam->SetValue(i, 2 * p.radius[i]);
    const auto m = static_cast<std::size_t>(p.material[i]);
    mat_name->SetValue(i, m < labels_.materials.size() ? labels_.materials[m] : std::to_string(m));
    if (fc) {
      double f[3] = {0, 0, 0};
      for (int k = 0; k < D; ++k) f[k] = (*extras.contact_force)[i][k];
      fc->SetTuple(i, f);
    }
    if (coord) coord->SetValue(i, (*extras.coordination)[i]);
    grid->InsertNextCell(VTK_VERTEX, 1, &i);
  }
  grid->SetPoints(pts);
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(diam), static_cast<vtkDataArray*>(vel),
                          static_cast<vtkDataArray*>(omega), static_cast<vtkDataArray*>(mat),
                          static_cast<vtkDataArray*>(band), static_cast<vtkDataArray*>(id)})
    grid->GetPointData()->AddArray(a);
  grid->GetPointData()->AddArray(mat_name);
  if (fc) grid->GetPointData()->AddArray(fc);
  if (coord) grid->GetPointData()->AddArray(coord);
  stamp_time(grid, t);
  vtkNew<vtkXMLUnstructuredGridWriter> wr;
  wr->SetInputData(grid);
  add_frame(wr, t, "particles", 0, particle_frames_++);
}

template <int D>
void FrameSeries::write_gas(double t, const GasSolver<D>& gas, const std::vector<double>* alpha) {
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
  scalar("alpha", alpha);  // Eqs. 25-27 (0 without bodies)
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
  stamp_time(img, t);
  vtkNew<vtkXMLImageDataWriter> wr;
  wr->SetInputData(img);
  add_frame(wr, t, "gas", 1, gas_frames_++);
}

template <int D>
void FrameSeries::write_bodies(double t, const std::vector<RigidBody<D>>& bodies) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkDoubleArray> vel;
  vel->SetName("velocity");
  vel->SetNumberOfComponents(3);
  vtkNew<vtkIntArray> index;
  index->SetName("body");
  auto body_name = name_array("body_name", 0), mat_name = name_array("material_name", 0);
  std::vector<Vec<3>> P;
  std::vector<std::array<int, 3>> T;
  auto add_point = [&](const RigidBody<D>& b, int bi, const Vec<3>& y) {
    const Vec<3> x = b.to_world(y);
    Vec<D> xd;
    for (int k = 0; k < D; ++k) xd[k] = x[k];
    const Vec<D> v = b.point_velocity(xd);
    double vv[3] = {0, 0, 0};
    for (int k = 0; k < D; ++k) vv[k] = v[k];
    vel->InsertNextTuple(vv);
    index->InsertNextValue(bi);
    body_name->InsertNextValue(b.name());
    const int m = b.material();
    mat_name->InsertNextValue(m < 0 ? std::string("none")
                                    : static_cast<std::size_t>(m) < labels_.materials.size() ? labels_.materials[m]
                                                                                              : std::to_string(m));
    return pts->InsertNextPoint(x[0], x[1], D == 2 ? 0.0 : x[2]);
  };
  for (std::size_t bi = 0; bi < bodies.size(); ++bi) {
    const RigidBody<D>& b = bodies[bi];
    b.shape().surface_mesh(P, T, 128);
    if (D == 3) {
      const vtkIdType first = pts->GetNumberOfPoints();
      for (const auto& y : P) add_point(b, static_cast<int>(bi), y);
      for (const auto& tri : T) {
        const vtkIdType ids[3] = {first + tri[0], first + tri[1], first + tri[2]};
        cells->InsertNextCell(3, ids);
      }
    } else {
      // The section by z = 0: one segment per triangle that the plane cuts.
      for (const auto& tri : T) {
        Vec<3> cut[2];
        int nc = 0;
        for (int e = 0; e < 3 && nc < 2; ++e) {
          const Vec<3>& p = P[tri[e]];
          const Vec<3>& q = P[tri[(e + 1) % 3]];
          if ((p[2] < 0) != (q[2] < 0)) {
            const double f = p[2] / (p[2] - q[2]);
            cut[nc++] = p + (q - p) * f;
          }
        }
        if (nc < 2) continue;
        const vtkIdType ids[2] = {add_point(b, static_cast<int>(bi), cut[0]), add_point(b, static_cast<int>(bi), cut[1])};
        cells->InsertNextCell(2, ids);
      }
    }
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  if (D == 3) poly->SetPolys(cells); else poly->SetLines(cells);
  poly->GetPointData()->AddArray(vel);
  poly->GetPointData()->AddArray(index);
  poly->GetPointData()->AddArray(body_name);
  poly->GetPointData()->AddArray(mat_name);
  vtkNew<vtkXMLPolyDataWriter> wr;
  // A container's surface (the pipe) reaches past the domain; ParaView
  // shows what is written, so the surface is cut at the domain's faces, one
  // plane at a time (a plane's function is linear along the long triangles
  // of an analytic surface, so the cut is exact; a box function is not).
  vtkSmartPointer<vtkPolyData> shown = poly.Get();
  if (labels_.clip_bodies && pts->GetNumberOfPoints() > 0) {
    for (int k = 0; k < D; ++k)
      for (int side = -1; side <= 1; side += 2) {
        vtkNew<vtkPlane> plane;
        double origin[3] = {0, 0, 0}, normal[3] = {0, 0, 0};
        origin[k] = side < 0 ? labels_.lower[k] : labels_.upper[k];
        normal[k] = -side;  // into the domain: the kept side
        plane->SetOrigin(origin);
        plane->SetNormal(normal);
        vtkNew<vtkClipPolyData> clip;
        clip->SetInputData(shown);
        clip->SetClipFunction(plane);
        clip->Update();
        auto cut = vtkSmartPointer<vtkPolyData>::New();  // detached from the filter (deleted below)
        cut->ShallowCopy(clip->GetOutput());
        shown = cut;
      }
  }
  stamp_time(shown, t);
  wr->SetInputData(shown);
  add_frame(wr, t, "bodies", 2, body_frames_++);
}

void FrameSeries::add_frame(vtkXMLWriter* wr, double t, const std::string& group, int part, std::size_t k) {
  char name[96];
  std::snprintf(name, sizeof name, "frames/%s_%06zu.%s", group.c_str(), k, wr->GetDefaultFileExtension());
  wr->SetFileName((fs::path(dir_) / name).c_str());
  wr->SetDataModeToBinary();  // inline: Debian 12's ParaView cannot read appended data (header)
  wr->SetCompressorTypeToZLib();
  errno = 0;
  if (wr->Write() != 1 || wr->GetErrorCode() != 0)
    throw RunError((fs::path(dir_) / name).string() + ": cannot write the VTK frame" + os_reason());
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
      o << "    <DataSet timestep=\"" << e.t << "\" group=\"" << e.group << "\" part=\"" << e.part << "\" name=\""
        << e.group << "\" file=\"" << e.file << "\"/>\n";
    o << "  </Collection>\n</VTKFile>\n";
    o.close();
    if (!o) throw RunError(tmp.string() + ": cannot write the series" + os_reason());
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw RunError(path.string() + ": cannot replace the series (" + ec.message() + ")");
}

void FrameSeries::save_state(StateWriter& w) const {
  std::vector<double> t;
  std::vector<std::int64_t> part;
  std::string files;
  for (const auto& e : entries_) {
    t.push_back(e.t);
    part.push_back(e.part);
    files += e.group + " " + e.file + "\n";
  }
  w.array("output/frames/time", t);
  w.array("output/frames/part", part);
  w.write_text("output/frames/files", files);
  w.array("output/frames/counts", std::vector<std::int64_t>{static_cast<std::int64_t>(particle_frames_),
                                                            static_cast<std::int64_t>(gas_frames_),
                                                            static_cast<std::int64_t>(body_frames_)});
}

void FrameSeries::load_state(const StateReader& r) {
  std::vector<double> t;
  std::vector<std::int64_t> part, counts;
  r.array("output/frames/time", t);
  r.array("output/frames/part", part, t.size());
  r.array("output/frames/counts", counts, 3);
  std::istringstream files(r.read_text("output/frames/files"));
  entries_.clear();
  for (std::size_t k = 0; k < t.size(); ++k) {
    Entry e{t[k], "", static_cast<int>(part[k]), ""};
    if (!(files >> e.group >> e.file)) r.fail("output/frames/files lists fewer frames than output/frames/time");
    entries_.push_back(e);
  }
  particle_frames_ = static_cast<std::size_t>(counts[0]);
  gas_frames_ = static_cast<std::size_t>(counts[1]);
  body_frames_ = static_cast<std::size_t>(counts[2]);
  write_pvd();
}

template void FrameSeries::write_particles<2>(double, const Particles<2>&, const ParticleExtras<2>&);
template void FrameSeries::write_particles<3>(double, const Particles<3>&, const ParticleExtras<3>&);
template void FrameSeries::write_gas<2>(double, const GasSolver<2>&, const std::vector<double>*);
template void FrameSeries::write_gas<3>(double, const GasSolver<3>&, const std::vector<double>*);
template void FrameSeries::write_bodies<2>(double, const std::vector<RigidBody<2>>&);
template void FrameSeries::write_bodies<3>(double, const std::vector<RigidBody<3>>&);

}  // namespace ibdem
