// One frame (frame_renderer.hpp). 2-D: seen along -z with a parallel camera
// that fits the domain. 3-D: a camera preset, the gas on a section plane,
// the particles near it, the bodies as translucent surfaces.
#include "frame_renderer.hpp"

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkClipPolyData.h>
#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "frame_parts.hpp"
#include "ibdem/render/offscreen_context.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem::render {

namespace fs = std::filesystem;

void OffscreenContext::attach(vtkGenericOpenGLRenderWindow* w, int width, int height) {
  vtkNew<vtkCallbackCommand> on_make_current;
  on_make_current->SetClientData(this);
  on_make_current->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<OffscreenContext*>(self)->make_current();
  });
  w->AddObserver(vtkCommand::WindowMakeCurrentEvent, on_make_current);
  w->SetSize(width, height);
  w->SetOffScreenRendering(true);
  w->SetMultiSamples(0);
  w->SetIsDirect(true);
  w->SetSupportsOpenGL(true);
  w->SetIsCurrent(true);
  w->SetReadyForRendering(true);
  w->SetMapped(1);
  make_current();
}

std::string OffscreenContext::gl_strings() {
  using GetString = const unsigned char* (*)(unsigned int);
  auto gs = reinterpret_cast<GetString>(gl_proc_address("glGetString"));
  auto str = [&](unsigned int e) {
    const unsigned char* s = gs ? gs(e) : nullptr;
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return str(0x1F01 /*GL_RENDERER*/) + ", OpenGL " + str(0x1F02 /*GL_VERSION*/);
}

namespace {

template <class Reader>
vtkSmartPointer<typename std::remove_pointer_t<decltype(std::declval<Reader>().GetOutput())>> read_part(
    const fs::path& dir, const std::string& file) {
  const fs::path path = dir / file;
  if (!fs::is_regular_file(path)) throw InputError("render: " + path.string() + ": listed in series.pvd but missing");
  vtkNew<Reader> r;
  vtkNew<vtkCallbackCommand> on_error;  // the reader's errors (it has no error getter)
  bool failed = false;
  on_error->SetClientData(&failed);
  on_error->SetCallback([](vtkObject*, unsigned long, void* flag, void*) { *static_cast<bool*>(flag) = true; });
  r->AddObserver(vtkCommand::ErrorEvent, on_error);
  r->SetFileName(path.c_str());
  r->Update();
  auto* out = r->GetOutput();
  if (!out || failed || r->GetErrorCode() != 0)
    throw InputError("render: " + path.string() + ": cannot read the VTK file (not VTK XML, or damaged)");
  using T = std::remove_pointer_t<decltype(r->GetOutput())>;
  vtkSmartPointer<T> keep = out;
  return keep;
}

void grow(double* box, const double* b) {
  for (int k = 0; k < 3; ++k) {
    box[2 * k] = std::min(box[2 * k], b[2 * k]);
    box[2 * k + 1] = std::max(box[2 * k + 1], b[2 * k + 1]);
  }
}

std::string time_label(double t) {
  char s[64];
  if (std::abs(t) < 1.0) std::snprintf(s, sizeof s, "t = %.3f ms", 1e3 * t);
  else std::snprintf(s, sizeof s, "t = %.4f s", t);
  return s;
}

// The gas cells of the layer that holds x[axis] = value, as a flat image at
// that value. InputError if the value lies outside the gas grid.
vtkSmartPointer<vtkImageData> gas_section(vtkImageData* g, int axis, double value) {
  int d[3];
  double o[3], h[3], b[6];
  g->GetDimensions(d);
  g->GetOrigin(o);
  g->GetSpacing(h);
  g->GetBounds(b);
  if (value < b[2 * axis] || value > b[2 * axis + 1]) {
    char msg[200];
    std::snprintf(msg, sizeof msg, "render: --section %c=%g: outside the gas grid (%c from %g to %g m)", 'x' + axis,
                  value, 'x' + axis, b[2 * axis], b[2 * axis + 1]);
    throw InputError(msg);
  }
  const int layer = std::clamp(static_cast<int>((value - o[axis]) / h[axis]), 0, d[axis] - 2);
  auto s = vtkSmartPointer<vtkImageData>::New();
  int ds[3] = {d[0], d[1], d[2]};
  double os[3] = {o[0], o[1], o[2]};
  ds[axis] = 1;
  os[axis] = value;
  s->SetDimensions(ds);
  s->SetOrigin(os);
  s->SetSpacing(h);
  vtkCellData* from = g->GetCellData();
  for (int a = 0; a < from->GetNumberOfArrays(); ++a) {
    vtkDataArray* src = from->GetArray(a);
    if (!src) continue;
    vtkSmartPointer<vtkDataArray> dst;
    dst.TakeReference(src->NewInstance());
    dst->SetName(src->GetName());
    dst->SetNumberOfComponents(src->GetNumberOfComponents());
    dst->SetNumberOfTuples(s->GetNumberOfCells());
    int ijk[3];
    for (ijk[2] = 0; ijk[2] < std::max(1, ds[2] - 1); ++ijk[2])
      for (ijk[1] = 0; ijk[1] < std::max(1, ds[1] - 1); ++ijk[1])
        for (ijk[0] = 0; ijk[0] < std::max(1, ds[0] - 1); ++ijk[0]) {
          int src_ijk[3] = {ijk[0], ijk[1], ijk[2]};
          src_ijk[axis] = layer;
          dst->SetTuple(s->ComputeCellId(ijk), g->ComputeCellId(src_ijk), src);
        }
    s->GetCellData()->AddArray(dst);
  }
  return s;
}

// The particles within one diameter of the plane x[axis] = value.
vtkSmartPointer<vtkPolyData> near_plane(vtkDataSet* p, int axis, double value) {
  vtkDataArray* d = p->GetPointData()->GetArray("diameter");
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkPointData* pd = out->GetPointData();
  pd->CopyAllocate(p->GetPointData());
  vtkIdType n = 0;
  for (vtkIdType i = 0; i < p->GetNumberOfPoints(); ++i) {
    const double* x = p->GetPoint(i);
    const double reach = d ? d->GetComponent(i, 0) : 0.0;
    if (std::abs(x[axis] - value) > reach) continue;
    pts->InsertNextPoint(x);
    pd->CopyData(p->GetPointData(), i, n++);
  }
  out->SetPoints(pts);
  return out;
}

// The bodies file's surfaces (3-D) or sections (2-D), clipped to `box`
// (an infinite cylinder's surface is longer than the domain), as an actor
// of `ren`; null without bodies.
vtkActor* add_bodies(vtkRenderer* ren, const fs::path& dir, const std::string& file, const double* box) {
  if (file.empty()) return nullptr;
  auto bodies = read_part<vtkXMLPolyDataReader>(dir, file);
  double b[6];
  const double pad = 1e-6 * std::max({box[1] - box[0], box[3] - box[2], box[5] - box[4]});
  for (int k = 0; k < 6; ++k) b[k] = box[k] + (k % 2 ? pad : -pad);
  // Six planes, one at a time: a plane's value is linear, so the clip cuts
  // long triangles exactly (a box function would drop those whose corners
  // all lie outside).
  vtkSmartPointer<vtkAlgorithm> last;
  for (int k = 0; k < 6; ++k) {
    vtkNew<vtkPlane> plane;
    double origin[3] = {0, 0, 0}, normal[3] = {0, 0, 0};
    origin[k / 2] = b[k];
    normal[k / 2] = k % 2 ? -1 : 1;  // keeps the side inside the box
    plane->SetOrigin(origin);
    plane->SetNormal(normal);
    vtkNew<vtkClipPolyData> clip;
    if (last) clip->SetInputConnection(last->GetOutputPort());
    else clip->SetInputData(bodies);
    clip->SetClipFunction(plane);
    last = clip;
  }
  vtkNew<vtkPolyDataMapper> m;
  m->SetInputConnection(last->GetOutputPort());
  m->ScalarVisibilityOff();
  vtkNew<vtkActor> a;
  a->SetMapper(m);
  ren->AddActor(a);
  return a;  // the renderer holds it
}

struct View {
  double dir[3] = {0, 0, 0}, up[3] = {0, 0, 0}, right[3] = {0, 0, 0};
  int normal = 0;  // the default section axis
  bool parallel = true;
};

void cross(const double* a, const double* b, double* c) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

// Camera presets for a 3-D domain: U = up (against gravity), L = the longer
// of the other two axes (a pipe's axis), S = the third. side: along S, L to
// the right; top: down along U, L to the right; end: along L; iso: from
// front, left and above (perspective).
View preset(const std::string& name, const double* box, int up_axis) {
  const int U = up_axis >= 0 ? up_axis : 2;
  const int a = (U + 1) % 3, b = (U + 2) % 3;
  const int L = box[2 * a + 1] - box[2 * a] >= box[2 * b + 1] - box[2 * b] ? a : b, S = 3 - U - L;
  View v;
  double Lh[3] = {0, 0, 0}, Sh[3] = {0, 0, 0}, Uh[3] = {0, 0, 0};
  Lh[L] = Sh[S] = Uh[U] = 1;
  auto set = [&](const double* dir, const double* up) {
    std::copy(dir, dir + 3, v.dir);
    std::copy(up, up + 3, v.up);
    cross(v.dir, v.up, v.right);
  };
  // Sh x Uh is +-Lh; the sign picks the side from which L runs to the right.
  double SxU[3];
  cross(Sh, Uh, SxU);
  const double sgn = SxU[L] > 0 ? 1 : -1;
  if (name == "top") {
    const double dir[3] = {-Uh[0], -Uh[1], -Uh[2]}, up[3] = {sgn * Sh[0], sgn * Sh[1], sgn * Sh[2]};
    set(dir, up);
    v.normal = U;
  } else if (name == "end") {
    set(Lh, Uh);
    v.normal = L;
  } else if (name == "iso") {
    double dir[3];
    for (int k = 0; k < 3; ++k) dir[k] = sgn * Sh[k] + 0.6 * Lh[k] - 0.7 * Uh[k];
    const double n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    for (double& x : dir) x /= n;
    double right[3], up[3];
    cross(dir, Uh, right);
    cross(right, dir, up);
    set(dir, up);
    v.normal = S;
    v.parallel = false;
  } else {
    const double dir[3] = {sgn * Sh[0], sgn * Sh[1], sgn * Sh[2]};
    set(dir, Uh);
    v.normal = S;
  }
  return v;
}

// The extent of the box seen along unit vector e (axis-aligned boxes).
double extent_along(const double* box, const double* e) {
  double s = 0;
  for (int k = 0; k < 3; ++k) s += std::abs(e[k]) * (box[2 * k + 1] - box[2 * k]);
  return s;
}

}  // namespace

FrameRenderer::FrameRenderer(int width, int height)
    : ctx_(make_offscreen_context(width, height)), window_(vtkGenericOpenGLRenderWindow::New()), w_(width), h_(height) {
  ctx_->attach(window_, width, height);
}

FrameRenderer::~FrameRenderer() { window_->Delete(); }

std::string FrameRenderer::description() const { return ctx_->description(); }

void FrameRenderer::render(const fs::path& dir, const SeriesFrame& f, const FrameStyle& st, const fs::path& png) {
  vtkNew<vtkRenderer> ren;
  ren->SetBackground(0.08, 0.08, 0.10);
  double box[6] = {1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
  bool two_d = st.dimensions != 3;
  vtkSmartPointer<vtkUnstructuredGrid> particles;
  if (!f.particles.empty()) {
    particles = read_part<vtkXMLUnstructuredGridReader>(dir, f.particles);
    if (particles->GetNumberOfPoints() > 0) {
      double b[6];
      particles->GetBounds(b);
      if (st.dimensions == 0 && b[5] - b[4] > 0) two_d = false;
      double dmax = 0;
      if (auto* d = particles->GetPointData()->GetArray("diameter")) dmax = d->GetRange()[1];
      for (int k = 0; k < 6; ++k) b[k] += (k % 2 ? 0.5 : -0.5) * dmax;
      grow(box, b);
    }
  }
  vtkSmartPointer<vtkImageData> gas;
  if (!f.gas.empty()) {
    if (fs::path(f.gas).extension() != ".vti")
      throw InputError("render: " + (dir / f.gas).string() + ": only gas frames on uniform grids (.vti) are drawn");
    gas = read_part<vtkXMLImageDataReader>(dir, f.gas);
    if (st.dimensions == 0 && gas->GetDimensions()[2] > 1) two_d = false;
    double b[6];
    gas->GetBounds(b);
    grow(box, b);
  }
  if (st.domain)  // the scene's domain: the same framing in every frame
    for (int k = 0; k < 6; ++k) box[k] = (*st.domain)[k];
  if (box[0] > box[1])  // nothing to frame
    for (int k = 0; k < 6; ++k) box[k] = k % 2 ? 1 : 0;
  if (two_d) box[4] = box[5] = 0;
  const double span = std::max({box[1] - box[0], box[3] - box[2], box[5] - box[4], 1e-12});
  Sidebar side(w_, h_);
  const double aspect = Sidebar::kLeft * w_ / h_;  // the part of the window left of the sidebar

  vtkCamera* cam = ren->GetActiveCamera();
  const double c[3] = {0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3]), 0.5 * (box[4] + box[5])};
  double ppm = 0;  // pixels per metre of a parallel camera; 0 = perspective
  double seen_width = box[1] - box[0];  // the domain's width on screen, m
  if (two_d) {
    const double layer = 1e-3 * span;  // gas below the particles, lines and bodies above
    if (gas) {
      double o[3];
      gas->GetOrigin(o);
      gas->SetOrigin(o[0], o[1], -layer);
      const double lift[3] = {0, 0, 2 * layer};
      add_gas(ren, gas, st, lift, true, side);
    }
    add_particles(ren, particles, st, true, side);
    if (vtkActor* a = add_bodies(ren, dir, f.bodies, box)) {  // dark section lines on top
      a->SetPosition(0, 0, 2 * layer);
      a->GetProperty()->SetColor(0.05, 0.05, 0.05);
      a->GetProperty()->SetLineWidth(3.0);
      a->GetProperty()->SetLighting(false);
    }
    const double half = 0.52 * std::max(box[3] - box[2], (box[1] - box[0]) / aspect);
    const double shift = (1 - Sidebar::kLeft) * half * w_ / h_;  // centre the domain left of the sidebar
    cam->ParallelProjectionOn();
    cam->SetFocalPoint(c[0] + shift, c[1], 0);
    cam->SetPosition(c[0] + shift, c[1], 10 * span);
    cam->SetViewUp(0, 1, 0);
    cam->SetParallelScale(half);
    ppm = h_ / (2 * half);
  } else {
    const View v = preset(st.view, box, st.up_axis);
    vtkSmartPointer<vtkDataSet> shown = particles;
    if (gas && st.field != "none") {
      const int axis = st.section_axis >= 0 ? st.section_axis : v.normal;
      const double value = st.section_value.value_or(c[axis]);
      auto section = gas_section(gas, axis, value);
      double lift[3] = {0, 0, 0};
      lift[axis] = (v.dir[axis] > 0 ? -1 : 1) * 1e-3 * span;
      add_gas(ren, section, st, lift, false, side);
      if (particles && !st.all_particles) shown = near_plane(particles, axis, value);
    }
    add_particles(ren, shown, st, false, side);
    if (vtkActor* a = add_bodies(ren, dir, f.bodies, box)) {  // translucent surfaces
      a->GetProperty()->SetColor(0.75, 0.80, 0.90);
      a->GetProperty()->SetOpacity(0.25);
      // Blended in the opaque pass, after everything else (the last actor):
      // VTK's order-independent translucency pass costs 0.2 s a frame on
      // llvmpipe, and one surface of one colour needs no sorting.
      a->ForceOpaqueOn();
    }
    const double ext_right = extent_along(box, v.right), ext_up = extent_along(box, v.up);
    seen_width = ext_right;
    const double half = 0.55 * std::max(ext_up, ext_right / aspect);
    const double shift = (1 - Sidebar::kLeft) * half * w_ / h_;
    double focal[3], pos[3];
    for (int k = 0; k < 3; ++k) focal[k] = c[k] + shift * v.right[k];
    const double dist = v.parallel ? 3 * span : 1.25 * half / std::tan(M_PI / 12);  // view angle 30 degrees
    for (int k = 0; k < 3; ++k) pos[k] = focal[k] - dist * v.dir[k];
    cam->SetFocalPoint(focal);
    cam->SetPosition(pos);
    cam->SetViewUp(v.up);
    cam->SetViewAngle(30);
    if (v.parallel) {
      cam->ParallelProjectionOn();
      cam->SetParallelScale(half);
      ppm = h_ / (2 * half);
    }
  }
  if (ppm > 0) side.scale(ppm, seen_width);
  side.place(ren);
  frame_text(ren, time_label(f.time), h_ / 60 + 4, h_ - h_ / 28 - h_ / 60 - 8, std::max(12, h_ / 28));
  ren->ResetCameraClippingRange();

  window_->AddRenderer(ren);
  window_->Render();
  write_window_png(window_, png.string(), "render");
  window_->RemoveRenderer(ren);
}

}  // namespace ibdem::render
