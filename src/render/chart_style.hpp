#pragma once
// The look shared by ibdem's charts (`ibdem plot`, probe_plots.cpp, and
// `ibdem study`, study_plot.cpp): palette, font and line sizes, axis style.
// Internal to ibdem_render.
#include <vtkAxis.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace ibdem::render {

// The series colours (Tableau 10): distinct, dark enough on white.
inline constexpr unsigned char kPalette[][3] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},
                                                {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127},
                                                {188, 189, 34},  {23, 190, 207}};

// Fonts and lines grow with the image: 1 at 1280 x 720 (the geometric mean,
// so that a wide, low plot keeps readable labels).
inline double size_factor(int width, int height) {
  return std::sqrt(static_cast<double>(width) * height / (1280.0 * 720.0));
}

// A font or line size of `v` points at 1280 x 720, scaled by k, at least 8.
inline int chart_px(double v, double k) { return std::max(8, static_cast<int>(std::lround(v * k))); }

// A chart in a context actor of a white renderer, ready to add to a window.
struct ChartScene {
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkContextActor> actor;
  vtkNew<vtkChartXY> chart;
  ChartScene() {
    renderer->SetBackground(1, 1, 1);
    actor->GetScene()->AddItem(chart);
    renderer->AddActor(actor);
  }
};

inline void style_chart_title(vtkChartXY* chart, const std::string& title, double k) {
  chart->SetTitle(title);
  chart->GetTitleProperties()->SetFontSize(chart_px(26, k));
  chart->GetTitleProperties()->SetColor(0, 0, 0);
  chart->GetTitleProperties()->BoldOn();
}

// A fixed range with the given ticks and their labels, black on white.
inline void style_chart_axis(vtkAxis* a, const std::string& title, double lo, double hi,
                             const std::vector<double>& ticks, const std::vector<std::string>& labels, double k) {
  a->SetTitle(title);
  a->SetBehavior(vtkAxis::FIXED);
  a->SetRange(lo, hi);
  vtkNew<vtkDoubleArray> pos;
  vtkNew<vtkStringArray> text;
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    pos->InsertNextValue(ticks[i]);
    text->InsertNextValue(labels[i]);
  }
  a->SetCustomTickPositions(pos, text);
  a->GetTitleProperties()->SetFontSize(chart_px(21, k));
  a->GetTitleProperties()->SetColor(0, 0, 0);
  a->GetTitleProperties()->BoldOff();
  a->GetTitleProperties()->ItalicOff();
  a->GetLabelProperties()->SetFontSize(chart_px(17, k));
  a->GetLabelProperties()->SetColor(0, 0, 0);
  a->GetPen()->SetColor(0, 0, 0);
  a->GetPen()->SetWidth(std::max(1.0f, static_cast<float>(1.5 * k)));
  a->GetGridPen()->SetColor(220, 220, 220);
}

}  // namespace ibdem::render
