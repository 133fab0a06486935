// The gas section of a frame (frame_parts.hpp): the field as cell colours
// with grey body cells, the bubble iso-line, the mean-velocity arrows.
#include <vtkActor.h>
#include <vtkArrowSource.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellDataToPointData.h>
#include <vtkContourFilter.h>
#include <vtkDataSetMapper.h>
#include <vtkDoubleArray.h>
#include <vtkGlyph3DMapper.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "colour_maps.hpp"
#include "frame_parts.hpp"

namespace ibdem::render {

namespace {

void unlit(vtkActor* a) {
  a->GetProperty()->SetLighting(false);
  a->GetProperty()->SetAmbient(1.0);
  a->GetProperty()->SetDiffuse(0.0);
}

// The field's value in each cell; the colour bar's title and label format.
struct FieldValues {
  std::vector<double> v;
  double lo = 0, hi = 1;
  std::string title;
  const char* format = "%.2f";
};

FieldValues field_values(vtkImageData* g, const std::string& field) {
  FieldValues f;
  const vtkIdType n = g->GetNumberOfCells();
  vtkCellData* cd = g->GetCellData();
  if (field == "speed") {
    vtkDataArray* u = cd->GetArray("velocity");
    if (!u) return f;
    for (vtkIdType c = 0; c < n; ++c) {
      double s = 0;
      for (int k = 0; k < u->GetNumberOfComponents(); ++k) s += u->GetComponent(c, k) * u->GetComponent(c, k);
      f.v.push_back(std::sqrt(s));
    }
    f.lo = 0;
    f.hi = std::max(1e-9, *std::max_element(f.v.begin(), f.v.end()));
    f.title = "gas speed\n(m/s)";
    f.format = "%.3g";
    return f;
  }
  vtkDataArray* a = cd->GetArray(field.c_str());
  if (!a) return f;
  for (vtkIdType c = 0; c < n; ++c) f.v.push_back(a->GetComponent(c, 0));
  const auto [mn_at, mx_at] = std::minmax_element(f.v.begin(), f.v.end());
  const double mn = *mn_at, mx = *mx_at;  // copies: the values change below
  if (field == "pressure") {
    // Gauge against the lowest pressure, rounded down to a whole pascal.
    const double p0 = std::floor(mn);
    for (double& p : f.v) p -= p0;
    f.lo = 0;
    f.hi = std::max(1e-6, mx - p0);
    char t[64];
    std::snprintf(t, sizeof t, "p - %.0f Pa", p0);
    f.title = t;
    f.format = "%.3g";
  } else {
    f.lo = std::min(0.35, mn);
    f.hi = 1.0;
    f.title = "void fraction";
  }
  return f;
}

// The in-plane axes of a section (the axes with more than one point).
std::vector<int> plane_axes(vtkImageData* g) {
  int d[3];
  g->GetDimensions(d);
  std::vector<int> ax;
  for (int k = 0; k < 3; ++k)
    if (d[k] > 1) ax.push_back(k);
  return ax;
}

void add_field(vtkRenderer* ren, vtkImageData* g, const std::string& field, Sidebar& side) {
  FieldValues f = field_values(g, field);
  if (f.v.empty()) return;
  auto lut = field_lut(field, f.lo, f.hi);
  vtkDataArray* alpha = g->GetCellData()->GetArray("alpha");
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetName("colours");
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(static_cast<vtkIdType>(f.v.size()));
  for (vtkIdType c = 0; c < static_cast<vtkIdType>(f.v.size()); ++c) {
    double col[3];
    if (alpha && alpha->GetComponent(c, 0) > 0.5) std::copy(kMaskGrey, kMaskGrey + 3, col);
    else lut->GetColor(f.v[c], col);
    for (int k = 0; k < 3; ++k) rgb->SetValue(3 * c + k, static_cast<unsigned char>(std::lround(255 * col[k])));
  }
  vtkNew<vtkImageData> shown;
  shown->CopyStructure(g);
  shown->GetCellData()->AddArray(rgb);
  vtkNew<vtkDataSetMapper> m;
  m->SetInputData(shown);
  m->SetScalarModeToUseCellFieldData();
  m->SelectColorArray("colours");
  m->SetColorModeToDirectScalars();
  m->ScalarVisibilityOn();
  vtkNew<vtkActor> a;
  a->SetMapper(m);
  unlit(a);
  ren->AddActor(a);
  side.bar(lut, f.title, f.format);
}

// The void fraction for the iso-line: inside bodies (alpha > 0.5, where it
// is 1) each cell takes the mean of its neighbours outside or already
// filled, in breadth-first order from the bodies' edges, so that the line
// does not run around the bodies wherever the bed touches them.
vtkSmartPointer<vtkDoubleArray> void_fraction_outside_bodies(vtkImageData* g, vtkDataArray* vf) {
  auto out = vtkSmartPointer<vtkDoubleArray>::New();
  out->SetName("void_fraction");
  out->SetNumberOfTuples(vf->GetNumberOfTuples());
  for (vtkIdType c = 0; c < vf->GetNumberOfTuples(); ++c) out->SetValue(c, vf->GetComponent(c, 0));
  vtkDataArray* alpha = g->GetCellData()->GetArray("alpha");
  const std::vector<int> ax = plane_axes(g);
  if (!alpha || ax.size() != 2) return out;
  int d[3];
  g->GetDimensions(d);
  const int na = d[ax[0]] - 1, nb = d[ax[1]] - 1;
  auto id = [&](int a, int b) {
    int ijk[3] = {0, 0, 0};
    ijk[ax[0]] = a;
    ijk[ax[1]] = b;
    return g->ComputeCellId(ijk);
  };
  std::vector<char> known(static_cast<std::size_t>(na) * nb);
  std::vector<std::pair<int, int>> todo;
  for (int a = 0; a < na; ++a)
    for (int b = 0; b < nb; ++b) known[a * nb + b] = alpha->GetComponent(id(a, b), 0) <= 0.5;
  const int step[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  auto next_to_known = [&](int a, int b) {
    for (const auto& s : step) {
      const int p = a + s[0], q = b + s[1];
      if (p >= 0 && p < na && q >= 0 && q < nb && known[p * nb + q]) return true;
    }
    return false;
  };
  for (int a = 0; a < na; ++a)
    for (int b = 0; b < nb; ++b)
      if (!known[a * nb + b] && next_to_known(a, b)) todo.emplace_back(a, b);
  while (!todo.empty()) {  // one ring of body cells per pass
    std::vector<std::pair<int, int>> ring;
    std::vector<double> value;
    for (auto [a, b] : todo) {
      if (known[a * nb + b]) continue;
      double sum = 0;
      int n = 0;
      for (const auto& s : step) {
        const int p = a + s[0], q = b + s[1];
        if (p >= 0 && p < na && q >= 0 && q < nb && known[p * nb + q]) sum += out->GetValue(id(p, q)), ++n;
      }
      ring.emplace_back(a, b);
      value.push_back(sum / n);
    }
    std::vector<std::pair<int, int>> next;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      out->SetValue(id(ring[k].first, ring[k].second), value[k]);
      known[ring[k].first * nb + ring[k].second] = 1;
    }
    for (auto [a, b] : ring)
      for (const auto& s : step) {
        const int p = a + s[0], q = b + s[1];
        if (p >= 0 && p < na && q >= 0 && q < nb && !known[p * nb + q]) next.emplace_back(p, q);
      }
    todo.swap(next);
  }
  return out;
}

// The segments of `lines` whose midpoints lie in gas cells outside bodies.
vtkSmartPointer<vtkPolyData> outside_bodies(vtkPolyData* lines, vtkImageData* g) {
  vtkDataArray* alpha = g->GetCellData()->GetArray("alpha");
  if (!alpha) return lines;
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->SetPoints(lines->GetPoints());
  vtkNew<vtkCellArray> kept;
  const vtkIdType* ids = nullptr;
  vtkIdType n = 0;
  vtkCellArray* in = lines->GetLines();
  for (in->InitTraversal(); in->GetNextCell(n, ids);) {
    double mid[3] = {0, 0, 0}, x[3], pc[3];
    for (vtkIdType k = 0; k < n; ++k) {
      lines->GetPoint(ids[k], x);
      for (int j = 0; j < 3; ++j) mid[j] += x[j] / n;
    }
    int ijk[3];
    if (n > 0 && g->ComputeStructuredCoordinates(mid, ijk, pc) && alpha->GetComponent(g->ComputeCellId(ijk), 0) > 0.5)
      continue;
    kept->InsertNextCell(n, ids);
  }
  out->SetLines(kept);
  return out;
}

void add_iso_line(vtkRenderer* ren, vtkImageData* g, const double lift[3]) {
  vtkDataArray* vf = g->GetCellData()->GetArray("void_fraction");
  if (!vf) return;
  vtkNew<vtkImageData> cells;
  cells->CopyStructure(g);
  // The contour filter reads the active scalars.
  cells->GetCellData()->SetScalars(void_fraction_outside_bodies(g, vf));
  vtkNew<vtkCellDataToPointData> to_points;
  to_points->SetInputData(cells);
  vtkNew<vtkContourFilter> iso;
  iso->SetInputConnection(to_points->GetOutputPort());
  iso->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "void_fraction");
  iso->SetValue(0, kBubbleVoidFraction);
  iso->Update();
  vtkNew<vtkPolyDataMapper> m;
  m->SetInputData(outside_bodies(iso->GetOutput(), g));
  m->ScalarVisibilityOff();
  vtkNew<vtkActor> a;
  a->SetMapper(m);
  a->SetPosition(lift[0], lift[1], lift[2]);
  a->GetProperty()->SetColor(1, 1, 1);
  a->GetProperty()->SetLineWidth(2.0);
  unlit(a);
  ren->AddActor(a);
}

// A flat arrow along +x from -0.5 to 0.5.
vtkSmartPointer<vtkPolyData> flat_arrow() {
  vtkNew<vtkPoints> p;
  const double xy[7][2] = {{-0.5, -0.03}, {0.22, -0.03}, {0.22, -0.12}, {0.5, 0.0}, {0.22, 0.12}, {0.22, 0.03}, {-0.5, 0.03}};
  for (const auto& q : xy) p->InsertNextPoint(q[0], q[1], 0);
  vtkNew<vtkCellArray> polys;
  const vtkIdType shaft[4] = {0, 1, 5, 6}, head[3] = {2, 3, 4};
  polys->InsertNextCell(4, shaft);
  polys->InsertNextCell(3, head);
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(p);
  pd->SetPolys(polys);
  return pd;
}

void add_arrows(vtkRenderer* ren, vtkImageData* g, int n, const double lift[3], bool flat, Sidebar& side) {
  vtkDataArray* u = g->GetCellData()->GetArray("velocity");
  vtkDataArray* alpha = g->GetCellData()->GetArray("alpha");
  const std::vector<int> ax = plane_axes(g);
  if (!u || ax.size() != 2 || n < 1) return;
  int d[3];
  double o[3], h[3];
  g->GetDimensions(d);
  g->GetOrigin(o);
  g->GetSpacing(h);
  const int na = d[ax[0]] - 1, nb = d[ax[1]] - 1;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkDoubleArray> vel;
  vel->SetName("mean_velocity");
  vel->SetNumberOfComponents(3);
  double vmax = 0;
  for (int ja = 0; ja < na; ja += n)
    for (int jb = 0; jb < nb; jb += n) {
      double sum[3] = {0, 0, 0}, centre[3] = {o[0], o[1], o[2]};
      int count = 0;
      for (int a = ja; a < std::min(na, ja + n); ++a)
        for (int b = jb; b < std::min(nb, jb + n); ++b) {
          int ijk[3] = {0, 0, 0};
          ijk[ax[0]] = a;
          ijk[ax[1]] = b;
          const vtkIdType c = g->ComputeCellId(ijk);
          if (alpha && alpha->GetComponent(c, 0) > 0.5) continue;
          for (int k = 0; k < 3 && k < u->GetNumberOfComponents(); ++k) sum[k] += u->GetComponent(c, k);
          ++count;
        }
      // Blocks mostly inside bodies get no arrow.
      if (2 * count < (std::min(na, ja + n) - ja) * (std::min(nb, jb + n) - jb)) continue;
      centre[ax[0]] += h[ax[0]] * 0.5 * (ja + std::min(na, ja + n));
      centre[ax[1]] += h[ax[1]] * 0.5 * (jb + std::min(nb, jb + n));
      double v[3] = {0, 0, 0};
      for (int k : ax) v[k] = sum[k] / count;  // the in-plane part
      vmax = std::max(vmax, std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
      pts->InsertNextPoint(centre);
      vel->InsertNextTuple(v);
    }
  char label[96];
  if (!(vmax > 0)) {
    std::snprintf(label, sizeof label, "gas at rest");
    side.text(label, 1);
    return;
  }
  const double block = n * std::min(h[ax[0]], h[ax[1]]);
  vtkNew<vtkPolyData> pd;
  pd->SetPoints(pts);
  pd->GetPointData()->AddArray(vel);
  vtkNew<vtkGlyph3DMapper> m;
  m->SetInputData(pd);
  if (flat) {
    m->SetSourceData(flat_arrow());
  } else {
    vtkNew<vtkArrowSource> arrow;
    arrow->SetArrowOrigin(vtkArrowSource::ArrowOrigins::Center);
    arrow->SetShaftRadius(0.03);
    arrow->SetTipRadius(0.1);
    m->SetSourceConnection(arrow->GetOutputPort());
  }
  m->SetOrientationArray("mean_velocity");
  m->SetOrientationModeToDirection();
  m->SetScaleArray("mean_velocity");
  m->SetScaleModeToScaleByMagnitude();
  m->SetScaleFactor(block / vmax);
  m->ScalarVisibilityOff();
  vtkNew<vtkActor> a;
  a->SetMapper(m);
  a->SetPosition(lift[0], lift[1], lift[2]);
  a->GetProperty()->SetColor(0.15, 0.95, 0.35);
  if (flat) unlit(a);
  ren->AddActor(a);
  std::snprintf(label, sizeof label, "longest arrow\n%.3g m/s", vmax);
  side.text(label, 2);
}

}  // namespace

void add_gas(vtkRenderer* ren, vtkImageData* g, const FrameStyle& st, const double lift[3], bool flat_arrows,
             Sidebar& side) {
  if (st.field != "none") {
    add_field(ren, g, st.field, side);
    add_iso_line(ren, g, lift);
  }
  if (st.arrows > 0) add_arrows(ren, g, st.arrows, lift, flat_arrows, side);
}

}  // namespace ibdem::render
