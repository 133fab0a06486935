// The frame's right column (frame_parts.hpp): colour bars, legends, labels
// and the length scale, stacked from the top.
#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkLegendBoxActor.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
#include <vtkRegularPolygonSource.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "frame_parts.hpp"

namespace ibdem::render {

void frame_text(vtkRenderer* ren, const std::string& s, int x, int y, int size) {
  vtkNew<vtkTextActor> t;
  t->SetInput(s.c_str());
  t->GetTextProperty()->SetFontSize(size);
  t->GetTextProperty()->SetColor(1, 1, 1);
  t->GetTextProperty()->ItalicOff();
  t->SetDisplayPosition(x, y);
  ren->AddActor2D(t);
}

Sidebar::Sidebar(int width, int height) : w_(width), h_(height), font_(std::max(10, height / 40)) {}

void Sidebar::bar(vtkLookupTable* lut, const std::string& title, const char* format) {
  vtkSmartPointer<vtkLookupTable> keep = lut;
  const int fs = font_;
  items_.push_back({0, [keep, title, format = std::string(format), fs, W = w_, H = h_](vtkRenderer* ren, int x, int y,
                                                                                        int w, int h) {
                      vtkNew<vtkScalarBarActor> b;
                      b->SetLookupTable(keep);
                      b->SetTitle(title.c_str());
                      b->SetNumberOfLabels(5);
                      b->SetLabelFormat(format.c_str());
                      b->SetPosition(static_cast<double>(x) / W, static_cast<double>(y) / H);
                      b->SetWidth(static_cast<double>(w) / W);
                      b->SetHeight(static_cast<double>(h) / H);
                      b->UnconstrainedFontSizeOn();
                      for (auto* p : {b->GetTitleTextProperty(), b->GetLabelTextProperty()}) {
                        p->SetFontSize(fs);
                        p->ItalicOff();
                      }
                      ren->AddActor2D(b);
                    }});
}

void Sidebar::legend(const std::vector<std::string>& names, const std::vector<std::array<double, 3>>& colours) {
  const int row = font_ * 3 / 2 + 2;
  items_.push_back({row * static_cast<int>(names.size()) + 8, [names, colours, W = w_, H = h_](
                                                                  vtkRenderer* ren, int x, int y, int w, int h) {
                      vtkNew<vtkRegularPolygonSource> disc;
                      disc->SetNumberOfSides(24);
                      disc->GeneratePolylineOff();
                      disc->Update();
                      vtkNew<vtkLegendBoxActor> l;
                      l->SetNumberOfEntries(static_cast<int>(names.size()));
                      for (std::size_t i = 0; i < names.size(); ++i) {
                        double c[3] = {colours[i][0], colours[i][1], colours[i][2]};
                        l->SetEntry(static_cast<int>(i), disc->GetOutput(), names[i].c_str(), c);
                      }
                      l->GetEntryTextProperty()->SetColor(1, 1, 1);
                      l->GetEntryTextProperty()->ItalicOff();
                      l->BorderOff();
                      l->SetPosition(static_cast<double>(x) / W, static_cast<double>(y) / H);
                      l->SetPosition2(static_cast<double>(w) / W, static_cast<double>(h) / H);
                      ren->AddActor2D(l);
                    }});
}

void Sidebar::text(const std::string& lines, int line_count) {
  const int fs = font_;
  items_.push_back({(fs * 4 / 3 + 2) * line_count + 8, [lines, fs](vtkRenderer* ren, int x, int y, int, int) {
                      frame_text(ren, lines, x, y + 3, fs);
                    }});
}

void Sidebar::scale(double ppm, double domain_width) {
  const double col = 0.8 * (0.99 - kLeft) * w_;  // the bar's longest in pixels
  const double want = std::min(domain_width / 5, col / ppm);
  if (!(want > 0) || !std::isfinite(want)) return;
  const double p = std::pow(10.0, std::floor(std::log10(want)));
  double len = p;
  for (double m : {2.0, 5.0})
    if (m * p <= want) len = m * p;
  char label[32];
  if (len >= 1.0) std::snprintf(label, sizeof label, "%g m", len);
  else if (len >= 1e-3) std::snprintf(label, sizeof label, "%g mm", len * 1e3);
  else std::snprintf(label, sizeof label, "%g \xc2\xb5m", len * 1e6);  // UTF-8 micro sign
  const int fs = font_, px = static_cast<int>(std::lround(len * ppm));
  items_.push_back({2 * fs + 16, [px, fs, text = std::string(label)](vtkRenderer* ren, int x, int y, int, int) {
                      const double y0 = y + 6, tick = fs / 2.0;
                      vtkNew<vtkPoints> pts;
                      const double xy[4][2] = {{0.0, y0 + tick}, {0.0, y0}, {double(px), y0}, {double(px), y0 + tick}};
                      for (int i = 0; i < 4; ++i) pts->InsertNextPoint(x + xy[i][0], xy[i][1], 0);
                      vtkNew<vtkCellArray> line;
                      const vtkIdType ids[4] = {0, 1, 2, 3};
                      line->InsertNextCell(4, ids);
                      vtkNew<vtkPolyData> pd;
                      pd->SetPoints(pts);
                      pd->SetLines(line);
                      vtkNew<vtkPolyDataMapper2D> m;
                      m->SetInputData(pd);
                      vtkNew<vtkActor2D> a;
                      a->SetMapper(m);
                      a->GetProperty()->SetColor(1, 1, 1);
                      a->GetProperty()->SetLineWidth(2);
                      ren->AddActor2D(a);
                      frame_text(ren, text, x, static_cast<int>(y0 + tick + 2), fs);
                    }});
}

void Sidebar::place(vtkRenderer* ren) const {
  const int x = static_cast<int>(kLeft * w_), w = static_cast<int>((0.99 - kLeft) * w_);
  const int top = h_ - h_ / 20, bottom = h_ / 40, gap = h_ / 60;
  int fixed = 0, shares = 0;
  for (const auto& it : items_) it.pixels ? fixed += it.pixels + gap : ++shares;
  const int share = shares ? std::max(h_ / 8, (top - bottom - fixed - gap * shares) / shares) : 0;
  int y = top;
  for (const auto& it : items_) {
    const int h = it.pixels ? it.pixels : share;
    y -= h;
    it.draw(ren, x, y, w, h);
    y -= gap;
  }
}

}  // namespace ibdem::render
