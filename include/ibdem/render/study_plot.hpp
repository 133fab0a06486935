#pragma once
// A log-log chart of points labelled with their names, drawn like the probe
// plots (vtkChartXY on the OSMesa context): `ibdem study`'s error against
// wall time (docs/accuracy.md).
#include <optional>
#include <string>
#include <vector>

namespace ibdem::render {

struct LogLogPoint {
  double x = 0, y = 0;  // > 0; others are left out
  std::string label;    // legend entry of the point
};

struct LogLogChart {
  std::string title, x_title, y_title;
  std::vector<LogLogPoint> points;
  // A fitted power law y = c x^slope drawn dashed through the points' centroid in log space.
  std::optional<double> slope;
  std::string slope_label;
  int width = 1280, height = 720;
};

// Writes the PNG; RunError if it cannot, InputError if no point is positive.
void plot_log_log(const LogLogChart& c, const std::string& png);

}  // namespace ibdem::render
