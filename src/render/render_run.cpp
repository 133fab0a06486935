// `ibdem render`: reads a run's series with VTK's XML readers and draws each
// frame headless (offscreen_context.hpp). A 2-D frame: the gas void
// fraction as a colour map with a scalar bar, particles to scale as
// instanced discs coloured by band, bodies on top, a time label. 3-D: the
// particles as instanced spheres, seen from the side.
#include "ibdem/render/render_run.hpp"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataSetMapper.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGlyph3DMapper.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRegularPolygonSource.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnstructuredGrid.h>
#include <vtkWindowToImageFilter.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <regex>
#include <sstream>

#include "ibdem/render/offscreen_context.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem::render {

namespace fs = std::filesystem;

std::vector<SeriesFrame> read_series(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError("render: " + dir + ": no such run folder");
  const fs::path pvd = fs::path(dir) / "series.pvd";
  std::ifstream in(pvd);
  if (!in)
    throw InputError("render: " + pvd.string() +
                     ": not found (a run writes it when [output] interval is set; run `ibdem run SCENE.toml --out " +
                     dir + "` first)");
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  const std::regex tag(R"(<DataSet\b([^>]*)/?>)"), attr(R"re((\w+)\s*=\s*"([^"]*)")re");
  std::vector<SeriesFrame> frames;
  std::map<std::string, std::size_t> by_time;  // the time as written: parts of one frame share it
  for (auto it = std::sregex_iterator(s.begin(), s.end(), tag); it != std::sregex_iterator(); ++it) {
    std::map<std::string, std::string> a;
    const std::string body = (*it)[1];
    for (auto jt = std::sregex_iterator(body.begin(), body.end(), attr); jt != std::sregex_iterator(); ++jt)
      a[(*jt)[1]] = (*jt)[2];
    if (!a.count("timestep") || !a.count("file"))
      throw InputError("render: " + pvd.string() + ": a DataSet without timestep or file");
    auto [pos, fresh] = by_time.try_emplace(a["timestep"], frames.size());
    if (fresh) {
      frames.emplace_back();
      frames.back().time = std::strtod(a["timestep"].c_str(), nullptr);
    }
    SeriesFrame& f = frames[pos->second];
    const std::string group = a.count("group") ? a["group"] : "";
    if (group == "gas") f.gas = a["file"];
    else if (group == "bodies") f.bodies = a["file"];
    else f.particles = a["file"];
  }
  if (frames.empty()) throw InputError("render: " + pvd.string() + ": lists no frame");
  std::stable_sort(frames.begin(), frames.end(), [](const auto& x, const auto& y) { return x.time < y.time; });
  return frames;
}

namespace {

template <class Reader>
vtkSmartPointer<typename std::remove_pointer_t<decltype(std::declval<Reader>().GetOutput())>> read_part(
    const fs::path& dir, const std::string& file) {
  const fs::path path = dir / file;
  if (!fs::is_regular_file(path)) throw InputError("render: " + path.string() + ": listed in series.pvd but missing");
  vtkNew<Reader> r;
  r->SetFileName(path.c_str());
  r->Update();
  auto* out = r->GetOutput();
  if (!out || r->GetErrorCode() != 0) throw InputError("render: " + path.string() + ": cannot read the VTK file");
  using T = std::remove_pointer_t<decltype(r->GetOutput())>;
  vtkSmartPointer<T> keep = out;
  return keep;
}

// The gas colour map: dense bed dark blue, bubbles (void fraction 1) pale yellow.
vtkSmartPointer<vtkLookupTable> void_fraction_lut(double lo) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  const int n = 256;
  lut->SetNumberOfTableValues(n);
  lut->SetTableRange(lo, 1.0);
  const double stops[][4] = {{0.0, 0.03, 0.06, 0.30}, {0.35, 0.10, 0.35, 0.70}, {0.7, 0.45, 0.75, 0.90},
                             {1.0, 1.00, 0.97, 0.75}};
  for (int i = 0; i < n; ++i) {
    const double f = static_cast<double>(i) / (n - 1);
    int k = 0;
    while (k < 2 && f > stops[k + 1][0]) ++k;
    const double w = (f - stops[k][0]) / (stops[k + 1][0] - stops[k][0]);
    lut->SetTableValue(i, stops[k][1] + w * (stops[k + 1][1] - stops[k][1]),
                       stops[k][2] + w * (stops[k + 1][2] - stops[k][2]),
                       stops[k][3] + w * (stops[k + 1][3] - stops[k][3]), 1.0);
  }
  return lut;
}

// Band colours: warm tones, distinct from the gas map.
vtkSmartPointer<vtkLookupTable> band_lut(int bands) {
  static const double palette[][3] = {{0.85, 0.30, 0.10}, {0.98, 0.72, 0.20}, {0.60, 0.15, 0.15},
                                      {0.95, 0.55, 0.60}, {0.55, 0.35, 0.15}, {0.90, 0.90, 0.90}};
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetNumberOfTableValues(bands);
  lut->SetTableRange(-0.5, bands - 0.5);
  for (int i = 0; i < bands; ++i) {
    const double* c = palette[i % 6];
    lut->SetTableValue(i, c[0], c[1], c[2], 1.0);
  }
  return lut;
}

void flat(vtkActor* a) {
  a->GetProperty()->SetLighting(false);
  a->GetProperty()->SetAmbient(1.0);
  a->GetProperty()->SetDiffuse(0.0);
}

void grow(double* box, const double* b) {
  for (int k = 0; k < 3; ++k) {
    box[2 * k] = std::min(box[2 * k], b[2 * k]);
    box[2 * k + 1] = std::max(box[2 * k + 1], b[2 * k + 1]);
  }
}

class FrameRenderer {
 public:
  FrameRenderer(int w, int h) : ctx_(w, h), w_(w), h_(h) {
    ctx_.attach(window_);
  }

  void render(const fs::path& dir, const SeriesFrame& f, const fs::path& png) {
    vtkNew<vtkRenderer> ren;
    ren->SetBackground(0.08, 0.08, 0.10);
    double box[6] = {1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
    bool two_d = true;
    vtkSmartPointer<vtkUnstructuredGrid> particles;
    if (!f.particles.empty()) {
      particles = read_part<vtkXMLUnstructuredGridReader>(dir, f.particles);
      if (particles->GetNumberOfPoints() > 0) {
        double b[6];
        particles->GetBounds(b);
        if (b[5] - b[4] > 0) two_d = false;
        double dmax = 0;
        if (auto* d = particles->GetPointData()->GetArray("diameter")) dmax = d->GetRange()[1];
        for (int k = 0; k < 6; ++k) b[k] += (k % 2 ? 0.5 : -0.5) * dmax;
        grow(box, b);
      }
    }
    vtkSmartPointer<vtkImageData> gas;
    if (!f.gas.empty()) {
      gas = read_part<vtkXMLImageDataReader>(dir, f.gas);
      if (gas->GetDimensions()[2] > 1) two_d = false;
      double b[6];
      gas->GetBounds(b);
      grow(box, b);
    }
    const double span = std::max({box[1] - box[0], box[3] - box[2], two_d ? 0.0 : box[5] - box[4], 1e-12});
    if (box[0] > box[1]) {  // nothing to frame
      for (int k = 0; k < 6; ++k) box[k] = k % 2 ? 1 : 0;
    }
    const double layer = 1e-3 * span;  // 2-D: gas below the particles, bodies above

    if (gas && two_d) {
      double lo = 0.35;
      if (auto* vf = gas->GetCellData()->GetArray("void_fraction")) lo = std::min(lo, vf->GetRange()[0]);
      auto lut = void_fraction_lut(lo);
      vtkNew<vtkDataSetMapper> m;
      m->SetInputData(gas);
      m->SetScalarModeToUseCellFieldData();
      m->SelectColorArray("void_fraction");
      m->SetLookupTable(lut);
      m->UseLookupTableScalarRangeOn();
      m->ScalarVisibilityOn();
      vtkNew<vtkActor> a;
      a->SetMapper(m);
      a->SetPosition(0, 0, -layer);
      flat(a);
      ren->AddActor(a);
      vtkNew<vtkScalarBarActor> bar;
      bar->SetLookupTable(lut);
      bar->SetTitle("void fraction");
      bar->SetNumberOfLabels(5);
      bar->SetLabelFormat("%.2f");
      bar->SetPosition(0.89, 0.08);
      bar->SetWidth(0.09);
      bar->SetHeight(0.84);
      bar->UnconstrainedFontSizeOn();
      const int fs = std::max(10, h_ / 40);
      bar->GetTitleTextProperty()->SetFontSize(fs);
      bar->GetLabelTextProperty()->SetFontSize(fs);
      bar->GetTitleTextProperty()->ItalicOff();
      bar->GetLabelTextProperty()->ItalicOff();
      ren->AddActor2D(bar);
    }

    if (particles && particles->GetNumberOfPoints() > 0) {
      vtkNew<vtkGlyph3DMapper> m;
      m->SetInputData(particles);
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
      if (particles->GetPointData()->GetArray("diameter")) {
        m->SetScaleArray("diameter");
        m->SetScaleModeToScaleByMagnitude();
        m->ScalingOn();
      }
      int bands = 1;
      if (auto* b = particles->GetPointData()->GetArray("band"))
        bands = std::max(1, static_cast<int>(std::lround(b->GetRange()[1])) + 1);
      m->SetLookupTable(band_lut(bands));
      m->UseLookupTableScalarRangeOn();
      m->SetScalarModeToUsePointFieldData();
      m->SelectColorArray("band");
      m->ScalarVisibilityOn();
      vtkNew<vtkActor> a;
      a->SetMapper(m);
      if (two_d) flat(a);
      ren->AddActor(a);
    }

    if (!f.bodies.empty() && two_d) {
      auto bodies = read_part<vtkXMLPolyDataReader>(dir, f.bodies);
      vtkNew<vtkPolyDataMapper> m;
      m->SetInputData(bodies);
      m->ScalarVisibilityOff();
      vtkNew<vtkActor> a;
      a->SetMapper(m);
      a->SetPosition(0, 0, layer);
      a->GetProperty()->SetColor(0.05, 0.05, 0.05);
      a->GetProperty()->SetLineWidth(3.0);
      flat(a);
      ren->AddActor(a);
    }

    char label[96];
    if (std::abs(f.time) < 1.0) std::snprintf(label, sizeof label, "t = %.3f ms", 1e3 * f.time);
    else std::snprintf(label, sizeof label, "t = %.4f s", f.time);
    vtkNew<vtkTextActor> text;
    text->SetInput(label);
    text->GetTextProperty()->SetFontSize(std::max(12, h_ / 28));
    text->GetTextProperty()->SetColor(1, 1, 1);
    text->SetDisplayPosition(h_ / 60 + 4, h_ - h_ / 28 - h_ / 60 - 8);
    ren->AddActor2D(text);

    vtkCamera* cam = ren->GetActiveCamera();
    const double cx = 0.5 * (box[0] + box[1]), cy = 0.5 * (box[2] + box[3]), cz = two_d ? 0.0 : 0.5 * (box[4] + box[5]);
    if (two_d) {
      // Leave the right 13% of the window to the scalar bar.
      const double aspect = 0.86 * w_ / h_;
      const double half = 0.52 * std::max(box[3] - box[2], (box[1] - box[0]) / aspect);
      const double shift = gas ? 0.07 * 2 * half * w_ / h_ : 0.0;
      cam->ParallelProjectionOn();
      cam->SetFocalPoint(cx + shift, cy, 0);
      cam->SetPosition(cx + shift, cy, 10 * span);
      cam->SetViewUp(0, 1, 0);
      cam->SetParallelScale(half);
    } else {
      cam->SetFocalPoint(cx, cy, cz);
      cam->SetPosition(cx, cy - 3 * span, cz + 0.3 * span);  // from the side (-y), z up
      cam->SetViewUp(0, 0, 1);
      cam->SetViewAngle(30);
    }
    ren->ResetCameraClippingRange();

    window_->AddRenderer(ren);
    window_->Render();
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(window_);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->Update();
    vtkNew<vtkPNGWriter> png_writer;
    png_writer->SetFileName(png.c_str());
    png_writer->SetInputConnection(grab->GetOutputPort());
    png_writer->Write();
    window_->RemoveRenderer(ren);
    if (png_writer->GetErrorCode() != 0 || !fs::is_regular_file(png))
      throw RunError("render: " + png.string() + ": cannot write the PNG");
  }

  std::string description() const { return ctx_.description(); }

 private:
  OffscreenContext ctx_;
  vtkNew<vtkGenericOpenGLRenderWindow> window_;
  int w_, h_;
};

}  // namespace

std::vector<RenderedFrame> render_run(const RenderOptions& o, std::ostream* log) {
  if (o.backend == "egl")
    throw InputError("render: --backend egl is not built in this version (use --backend osmesa, the default)");
  if (o.backend != "osmesa") throw InputError("render: --backend " + o.backend + ": expected osmesa or egl");
  if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
    throw InputError("render: --width/--height " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     ": expected whole numbers from 16 to 8192");
  const std::vector<SeriesFrame> frames = read_series(o.dir);
  std::vector<std::size_t> todo;
  if (o.all) {
    for (std::size_t i = 0; i < frames.size(); ++i) todo.push_back(i);
  } else if (o.frame) {
    if (*o.frame >= frames.size())
      throw InputError("render: --frame " + std::to_string(*o.frame) + ": the run has frames 0 to " +
                       std::to_string(frames.size() - 1));
    todo.push_back(*o.frame);
  } else {
    todo.push_back(frames.size() - 1);
  }
  const fs::path dir(o.dir), out = dir / "renders";
  fs::create_directories(out);
  FrameRenderer r(o.width, o.height);
  std::vector<RenderedFrame> done;
  for (std::size_t i : todo) {
    const auto t0 = std::chrono::steady_clock::now();
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06zu.png", i);
    const fs::path png = out / name;
    r.render(dir, frames[i], png);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    done.push_back({i, frames[i].time, png.string(), s});
    if (log) {
      if (done.size() == 1) *log << "ibdem: render: " << r.description() << "\n";
      *log << "ibdem: frame " << i << " (t = " << frames[i].time << " s) -> " << png.string() << " (" << s
           << " s)\n";
    }
  }
  return done;
}

}  // namespace ibdem::render
