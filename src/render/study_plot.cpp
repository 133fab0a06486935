// The log-log chart of `ibdem study` (study_plot.hpp): the values are drawn
// as log10 of themselves on linear axes with ticks at 1, 2 and 5 per decade
// labelled in the original numbers, so that the chart's range and ticks are
// under our control (vtkAxis' own log scale picks its ticks itself).
#include "ibdem/render/study_plot.hpp"

#include <vtkChartLegend.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderer.h>
#include <vtkTable.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "chart_style.hpp"
#include "ibdem/render/offscreen_context.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem::render {

namespace {

struct LogAxis {
  double lo = 0, hi = 1;
  std::vector<double> ticks;
  std::vector<std::string> labels;
};

std::string tick_label(double v) {
  char buf[32];
  const double e = std::floor(std::log10(v) + 1e-9);
  if (e >= -2 && e <= 3) std::snprintf(buf, sizeof buf, "%g", v);
  else std::snprintf(buf, sizeof buf, "%.0e", v);
  return buf;
}

// [lo, hi] in log10 with a margin; ticks at decades, and at 2 and 5 times
// them where the range spans under three decades.
LogAxis log_axis(double lo, double hi) {
  LogAxis a;
  double l = std::log10(lo), h = std::log10(hi);
  const double pad = std::max(0.08 * (h - l), 0.15);
  a.lo = l - pad;
  a.hi = h + pad;
  const bool fine = a.hi - a.lo < 3.0;
  for (int e = static_cast<int>(std::floor(a.lo)); e <= static_cast<int>(std::ceil(a.hi)); ++e)
    for (double m : {1.0, 2.0, 5.0}) {
      if (m != 1.0 && !fine) continue;
      const double v = m * std::pow(10.0, e), t = std::log10(v);
      if (t >= a.lo && t <= a.hi) {
        a.ticks.push_back(t);
        a.labels.push_back(tick_label(v));
      }
    }
  return a;
}

}  // namespace

void plot_log_log(const LogLogChart& c, const std::string& png) {
  std::vector<LogLogPoint> pts;
  for (const auto& p : c.points)
    if (p.x > 0 && p.y > 0 && std::isfinite(p.x) && std::isfinite(p.y)) pts.push_back(p);
  if (pts.empty()) throw InputError("plot: " + png + ": no point with positive values to draw on log-log axes");
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  for (const auto& p : pts) {
    xlo = std::min(xlo, p.x), xhi = std::max(xhi, p.x);
    ylo = std::min(ylo, p.y), yhi = std::max(yhi, p.y);
  }
  const LogAxis ax = log_axis(xlo, xhi), ay = log_axis(ylo, yhi);

  const std::unique_ptr<OffscreenContext> ctx = make_offscreen_context(c.width, c.height);
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  ctx->attach(window, c.width, c.height);
  const double k = size_factor(c.width, c.height);
  ChartScene scene;
  vtkRenderer* ren = scene.renderer;
  vtkChartXY* chart = scene.chart;
  style_chart_title(chart, c.title, k);
  chart->SetHiddenAxisBorder(chart_px(45, k));
  style_chart_axis(chart->GetAxis(vtkAxis::BOTTOM), c.x_title, ax.lo, ax.hi, ax.ticks, ax.labels, k);
  style_chart_axis(chart->GetAxis(vtkAxis::LEFT), c.y_title, ay.lo, ay.hi, ay.ticks, ay.labels, k);

  auto table_of = [](const std::vector<double>& x, const std::vector<double>& y) {
    vtkNew<vtkTable> t;
    vtkNew<vtkDoubleArray> xa, ya;
    xa->SetName("x");
    ya->SetName("y");
    for (std::size_t i = 0; i < x.size(); ++i) {
      xa->InsertNextValue(x[i]);
      ya->InsertNextValue(y[i]);
    }
    t->AddColumn(xa);
    t->AddColumn(ya);
    return vtkSmartPointer<vtkTable>(t.Get());
  };
  std::vector<vtkSmartPointer<vtkTable>> keep;
  // The points joined in the order of x, thin and grey.
  std::vector<LogLogPoint> sorted = pts;
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.x < b.x; });
  if (sorted.size() > 1) {
    std::vector<double> x, y;
    for (const auto& p : sorted) x.push_back(std::log10(p.x)), y.push_back(std::log10(p.y));
    keep.push_back(table_of(x, y));
    vtkPlot* line = chart->AddPlot(vtkChart::LINE);
    line->SetInputData(keep.back(), 0, 1);
    line->SetColor(150, 150, 150, 255);
    line->SetWidth(static_cast<float>(std::max(1.0, 1.5 * k)));
    line->SetLabel("runs");
  }
  if (c.slope && sorted.size() > 1) {  // the fitted power law through the centroid
    double mx = 0, my = 0;
    for (const auto& p : sorted) mx += std::log10(p.x) / sorted.size(), my += std::log10(p.y) / sorted.size();
    const double x0 = std::log10(sorted.front().x), x1 = std::log10(sorted.back().x);
    keep.push_back(table_of({x0, x1}, {my + *c.slope * (x0 - mx), my + *c.slope * (x1 - mx)}));
    vtkPlot* fit = chart->AddPlot(vtkChart::LINE);
    fit->SetInputData(keep.back(), 0, 1);
    fit->SetColor(0, 0, 0, 255);
    fit->SetWidth(static_cast<float>(std::max(1.0, 1.5 * k)));
    fit->GetPen()->SetLineType(vtkPen::DASH_LINE);
    fit->SetLabel(c.slope_label);
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    keep.push_back(table_of({std::log10(pts[i].x)}, {std::log10(pts[i].y)}));
    vtkPlot* p = chart->AddPlot(vtkChart::POINTS);
    p->SetInputData(keep.back(), 0, 1);
    const unsigned char* col = kPalette[i % 10];
    p->SetColor(col[0], col[1], col[2], 255);
    p->SetWidth(static_cast<float>(std::max(2.0, 2.5 * k)));
    if (auto* pp = vtkPlotPoints::SafeDownCast(p)) {
      pp->SetMarkerStyle(static_cast<int>(i / 10) % 2 ? vtkPlotPoints::SQUARE : vtkPlotPoints::CIRCLE);
      pp->SetMarkerSize(static_cast<float>(chart_px(14, k)));
    }
    p->SetLabel(pts[i].label);
  }
  chart->SetShowLegend(true);
  chart->GetLegend()->SetLabelSize(chart_px(17, k));
  chart->GetLegend()->SetSymbolWidth(chart_px(30, k));
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  chart->GetLegend()->SetInline(false);

  const std::filesystem::path out(png);
  if (out.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(out.parent_path(), ec);
  }
  window->AddRenderer(ren);
  window->Render();
  write_window_png(window, png, "plot");
  window->RemoveRenderer(ren);
}

}  // namespace ibdem::render
