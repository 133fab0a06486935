// The particles of a frame (frame_parts.hpp): instanced glyphs to scale,
// coloured by band, material or speed.
#include <vtkActor.h>
#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkGlyph3DMapper.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRegularPolygonSource.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "colour_maps.hpp"
#include "frame_parts.hpp"

namespace ibdem::render {

namespace {

// The lookup table and colour array for the style; legends and bars go to the sidebar.
vtkSmartPointer<vtkLookupTable> colouring(vtkPolyData* pd, const FrameStyle& st, std::string& array, Sidebar& side) {
  vtkPointData* p = pd->GetPointData();
  if (st.color_by == "speed") {
    vtkNew<vtkDoubleArray> speed;
    speed->SetName("speed");
    double hi = 0;
    if (vtkDataArray* v = p->GetArray("velocity")) {
      for (vtkIdType i = 0; i < v->GetNumberOfTuples(); ++i) {
        double s = 0;
        for (int k = 0; k < v->GetNumberOfComponents(); ++k) s += v->GetComponent(i, k) * v->GetComponent(i, k);
        speed->InsertNextValue(std::sqrt(s));
        hi = std::max(hi, std::sqrt(s));
      }
    }
    p->AddArray(speed);
    array = "speed";
    auto lut = particle_speed_lut(std::max(hi, 1e-9));
    side.bar(lut, "particle speed\n(m/s)", "%.3g");
    return lut;
  }
  if (st.color_by == "material") {
    std::set<int> used;
    int n = static_cast<int>(st.materials.size());
    if (vtkDataArray* m = p->GetArray("material"))
      for (vtkIdType i = 0; i < m->GetNumberOfTuples(); ++i) {
        const int k = static_cast<int>(std::lround(m->GetComponent(i, 0)));
        used.insert(k);
        n = std::max(n, k + 1);
      }
    auto lut = material_lut(std::max(n, 1));
    std::vector<std::string> names;
    std::vector<std::array<double, 3>> colours;
    for (int k : used) {
      names.push_back(k >= 0 && k < static_cast<int>(st.materials.size()) ? st.materials[k]
                                                                          : "material " + std::to_string(k));
      const double* c = lut->GetTableValue(k);
      colours.push_back({c[0], c[1], c[2]});
    }
    if (!names.empty()) side.legend(names, colours);
    array = "material";
    return lut;
  }
  int bands = st.bands;
  if (vtkDataArray* b = p->GetArray("band")) bands = std::max(bands, static_cast<int>(std::lround(b->GetRange()[1])) + 1);
  array = "band";
  return band_lut(std::max(1, bands));
}

}  // namespace

void add_particles(vtkRenderer* ren, vtkDataSet* particles, const FrameStyle& st, bool two_d, Sidebar& side) {
  if (!particles || particles->GetNumberOfPoints() == 0) return;
  // A copy of the points and their arrays (a colour array may be added).
  vtkNew<vtkPolyData> pd;
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (vtkIdType i = 0; i < particles->GetNumberOfPoints(); ++i) pts->InsertNextPoint(particles->GetPoint(i));
  pd->SetPoints(pts);
  pd->GetPointData()->ShallowCopy(particles->GetPointData());
  vtkNew<vtkGlyph3DMapper> m;
  m->SetInputData(pd);
  if (two_d) {
    vtkNew<vtkRegularPolygonSource> disc;
    disc->SetNumberOfSides(24);
    disc->SetRadius(0.5);  // scaled by the diameter
    disc->GeneratePolylineOff();
    disc->GeneratePolygonOn();
    m->SetSourceConnection(disc->GetOutputPort());
  } else {
    vtkNew<vtkSphereSource> ball;
    ball->SetRadius(0.5);
    ball->SetThetaResolution(12);
    ball->SetPhiResolution(8);
    m->SetSourceConnection(ball->GetOutputPort());
  }
  m->OrientOff();
  if (pd->GetPointData()->GetArray("diameter")) {
    m->SetScaleArray("diameter");
    m->SetScaleModeToScaleByMagnitude();
    m->ScalingOn();
  }
  std::string array;
  auto lut = colouring(pd, st, array, side);
  m->SetLookupTable(lut);
  m->UseLookupTableScalarRangeOn();
  m->SetScalarModeToUsePointFieldData();
  m->SelectColorArray(array.c_str());
  m->ScalarVisibilityOn();
  vtkNew<vtkActor> a;
  a->SetMapper(m);
  if (two_d) {
    a->GetProperty()->SetLighting(false);
    a->GetProperty()->SetAmbient(1.0);
    a->GetProperty()->SetDiffuse(0.0);
  }
  ren->AddActor(a);
}

}  // namespace ibdem::render
