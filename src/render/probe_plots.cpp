// `ibdem plot`: probe CSVs as PNG charts (docs/plots.md). Everything is read
// and checked first (probe_csv.hpp), then each plot is a vtkChartXY in a
// vtkContextScene, shown by a vtkContextActor in a renderer of a
// vtkGenericOpenGLRenderWindow on the OSMesa context (offscreen_context.hpp)
// and written with vtkPNGWriter.
#include "ibdem/render/probe_plots.hpp"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <ostream>
#include <set>

#include "chart_style.hpp"
#include "ibdem/render/offscreen_context.hpp"
#include "ibdem/render/probe_csv.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem::render {

namespace fs = std::filesystem;

namespace {

// What a column measures, in the unit it is drawn in (value x scale).
struct ColumnInfo {
  std::string quantity, unit;
  double scale = 1.0;
  bool displacement = false;  // drawn as the change from the run's first value
};

bool is_axis_name(const std::string& c, const std::string& prefix) {
  return c.size() == prefix.size() + 1 && c.compare(0, prefix.size(), prefix) == 0 &&
         std::string("xyz").find(c.back()) != std::string::npos;
}


// Units of the probe columns (src/probes/*.cpp, interface.md [[probes]]).
// Lengths in mm; times in s (ms when below a second, chosen later).
ColumnInfo column_info(const std::string& type, const std::string& c) {
  if (type == "trace" || type == "body") {
    if (is_axis_name(c, "")) return {"position", "mm", 1e3};
    if (is_axis_name(c, "v")) return {"velocity", "m/s"};
    if (is_axis_name(c, "w") || is_axis_name(c, "omega_")) return {"angular velocity", "rad/s"};
    if (is_axis_name(c, "force_gas_")) return {"gas force", "N"};
    if (is_axis_name(c, "force_contact_")) return {"contact force", "N"};
    if (is_axis_name(c, "torque_gas_")) return {"gas torque", "N m"};
    if (is_axis_name(c, "torque_contact_")) return {"contact torque", "N m"};
    if (c == "id") return {"particle id", "-"};
  } else if (type == "gas_point") {
    if (c == "p") return {"pressure", "Pa"};
    if (c == "rho") return {"gas density", "kg/m^3"};
    if (is_axis_name(c, "u")) return {"gas velocity", "m/s"};
    if (c == "void_fraction") return {"void fraction", "-"};
  } else if (type == "pressure_drop") {
    if (c == "dp") return {"pressure drop", "Pa"};
  } else if (type == "relative_height") {
    if (c == "dh") return {"relative height", "mm", 1e3};
  } else if (type == "gas_mass") {
    if (c == "mass") return {"gas mass", "kg"};
  } else if (type == "annulus_void_fraction") {
    if (c == "top" || c == "bottom" || c == "left" || c == "right") return {"void fraction", "-"};
    if (is_axis_name(c, "body_")) return {"body displacement", "mm", 1e3, true};
  } else if (type == "residence_index") {
    if (c == "I") return {"residence index", "-"};
    if (c == "t_mean") return {"mean residence time", "s"};
  } else if (type == "wall") {
    if (is_axis_name(c, "force_")) return {"force on the wall", "N"};
    if (is_axis_name(c, "impulse_")) return {"impulse on the wall", "N s"};
  }
  if (c == "t") return {"time", "s"};
  return {};
}

struct Line {
  std::string label;
  std::vector<double> x, y;
  int axis = 0;  // 0 left, 1 right
};

// An axis as drawn: its range and tick marks with their labels.
struct AxisLayout {
  double lo = 0, hi = 1;
  std::vector<double> ticks;
  std::vector<std::string> labels;
};

// One plot, checked and in drawing units, before anything is drawn.
struct PlotSpec {
  ProbePlot result;
  std::string title;
  std::vector<Line> lines;
  bool bars = false;
  double bar_lo = 0, bar_hi = 0;  // histograms: the outer bin edges
  AxisLayout x, y[2];
  int legend_h = 2, legend_v = 3;  // vtkChartLegend::RIGHT, TOP
  bool legend_inside = true;       // false: no free corner, the legend goes right of the plot
};

struct RunProbes {
  std::string dir, label;
  std::vector<ProbeEntry> probes;
  const ProbeEntry* find(const std::string& name) const {
    for (const auto& p : probes)
      if (p.name == name) return &p;
    return nullptr;
  }
  std::string names() const {
    std::string s;
    for (const auto& p : probes) s += (s.empty() ? "" : ", ") + p.name;
    return s.empty() ? "none" : s;
  }
};

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

std::string folder_label(const std::string& dir) {
  fs::path p = fs::path(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  const std::string name = p.filename().string();
  return name.empty() || name == "." ? dir : name;
}

bool finite_any(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// The largest |y| of the lines on an axis.
double max_abs(const std::vector<Line>& lines, int axis) {
  double m = 0;
  for (const auto& l : lines)
    if (l.axis == axis)
      for (double v : l.y)
        if (std::isfinite(v)) m = std::max(m, std::abs(v));
  return m;
}

// The tables of one probe in every run that has rows; notes for the others.
struct ProbeData {
  std::vector<const RunProbes*> runs;
  std::vector<ProbeTable> tables;
};

PlotSpec histogram_plot(const std::string& name, const ProbeEntry& e, const ProbeData& d, const PlotOptions& o) {
  PlotSpec s;
  s.result.histogram = true;
  for (const auto& c : o.columns)
    if (c != "fraction")
      throw InputError("plot: --columns " + c + ": " + name +
                       " is a velocity histogram (bin_lower,bin_upper,fraction); it has the one column 'fraction'");
  s.bars = d.tables.size() == 1;
  s.bar_lo = INFINITY;
  s.bar_hi = -INFINITY;
  for (std::size_t r = 0; r < d.tables.size(); ++r) {
    const ProbeTable& t = d.tables[r];
    const int lo = t.column("bin_lower"), hi = t.column("bin_upper"), f = t.column("fraction");
    if (lo < 0 || hi < 0 || f < 0)
      throw InputError("plot: " + t.path + ": a velocity_histogram has the columns bin_lower,bin_upper,fraction; found " +
                       join(t.columns, ","));
    for (const auto& row : t.rows) {
      s.bar_lo = std::min(s.bar_lo, row[lo]);
      s.bar_hi = std::max(s.bar_hi, row[hi]);
    }
    Line l;
    l.label = d.tables.size() > 1 ? d.runs[r]->label : "fraction";
    if (s.bars) {
      for (const auto& row : t.rows) {
        l.x.push_back(0.5 * (row[lo] + row[hi]));
        l.y.push_back(row[f]);
      }
    } else {  // a step line along the bin edges, down to 0 at both ends
      l.x.push_back(t.rows.front()[lo]);
      l.y.push_back(0.0);
      for (const auto& row : t.rows) {
        l.x.insert(l.x.end(), {row[lo], row[hi]});
        l.y.insert(l.y.end(), {row[f], row[f]});
      }
      l.x.push_back(t.rows.back()[hi]);
      l.y.push_back(0.0);
    }
    s.lines.push_back(std::move(l));
  }
  const std::string& c = e.component;
  s.result.x.title = e.type.empty() || c.empty() ? "velocity (m/s)"
                     : c == "magnitude"          ? "speed |v| (m/s)"
                                                 : "velocity " + c + " (m/s)";
  s.result.left.title = "number fraction";
  return s;
}

// The default columns of a time-series probe (docs/plots.md).
std::vector<std::string> default_columns(const ProbeEntry& e, const ProbeData& d) {
  const ProbeTable& t = d.tables.front();
  std::vector<std::string> c;
  auto add_if = [&](auto pred) {
    for (std::size_t i = 1; i < t.columns.size(); ++i)
      if (pred(t.columns[i])) c.push_back(t.columns[i]);
  };
  const std::string& type = e.type;
  if (type == "trace") add_if([](const std::string& s) { return is_axis_name(s, ""); });
  else if (type == "body") {
    add_if([](const std::string& s) { return is_axis_name(s, ""); });
    add_if([](const std::string& s) { return is_axis_name(s, "v"); });
  } else if (type == "gas_point") add_if([](const std::string& s) { return s == "p" || s == "void_fraction"; });
  else if (type == "annulus_void_fraction") {
    add_if([](const std::string& s) { return !is_axis_name(s, "body_"); });
    // The body's displacement on the right axis, where the body moves.
    add_if([&](const std::string& s) {
      if (!is_axis_name(s, "body_")) return false;
      for (const auto& tab : d.tables) {
        const int k = tab.column(s);
        double lo = INFINITY, hi = -INFINITY;
        for (const auto& row : tab.rows)
          if (k >= 0 && std::isfinite(row[k])) lo = std::min(lo, row[k]), hi = std::max(hi, row[k]);
        if (hi - lo > 1e-12 * std::max(1.0, std::abs(hi))) return true;
      }
      return false;
    });
  } else add_if([](const std::string& s) { return s != "id"; });
  return c;
}

PlotSpec series_plot(const std::string& name, const ProbeEntry& e, const ProbeData& d, const PlotOptions& o) {
  PlotSpec s;
  const ProbeTable& first = d.tables.front();
  const std::string xcol = first.columns.front();
  for (const auto& t : d.tables)
    if (t.columns.front() != xcol)
      throw InputError("plot: " + t.path + ": the first column is " + t.columns.front() + ", expected " + xcol +
                       " as in " + first.path);
  std::vector<std::string> cols = o.columns.empty() ? default_columns(e, d) : o.columns;
  for (const auto& c : cols) {
    if (c == xcol) throw InputError("plot: --columns " + c + ": that is the x axis of " + name);
    for (const auto& t : d.tables)
      if (t.column(c) < 0)
        throw InputError("plot: --columns " + c + ": " + t.path + " has no such column; its columns are " +
                         join(t.columns, ", "));
  }
  if (cols.empty()) throw InputError("plot: " + first.path + ": no column to draw besides " + xcol);

  // Units: one y axis per unit, at most two.
  std::vector<ColumnInfo> info;
  std::vector<std::string> units;
  std::vector<int> axis;
  for (const auto& c : cols) {
    info.push_back(column_info(e.type, c));
    auto it = std::find(units.begin(), units.end(), info.back().unit);
    if (it == units.end()) units.push_back(info.back().unit);
    axis.push_back(static_cast<int>(std::find(units.begin(), units.end(), info.back().unit) - units.begin()));
  }
  if (units.size() > 2) {
    std::vector<std::string> u;
    for (const auto& x : units) u.push_back(x.empty() ? "(none)" : x);
    throw InputError("plot: " + name + ": the columns " + join(cols, ",") + " have the units " + join(u, ", ") +
                     "; a plot has two y axes (choose columns of at most two units with --columns)");
  }

  const bool trace_ids = first.column("id") >= 0 && e.type == "trace";
  for (std::size_t r = 0; r < d.tables.size(); ++r) {
    const ProbeTable& t = d.tables[r];
    // Rows by particle id for a trace of several particles.
    std::vector<double> ids;
    const int id_col = trace_ids ? t.column("id") : -1;
    if (id_col >= 0)
      for (const auto& row : t.rows)
        if (std::find(ids.begin(), ids.end(), row[id_col]) == ids.end()) ids.push_back(row[id_col]);
    if (ids.size() <= 1) ids.assign(1, std::nan(""));
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const int ci = t.column(cols[k]);
      for (double id : ids) {
        Line l;
        l.axis = axis[k];
        std::vector<std::string> parts;
        if (d.tables.size() > 1) parts.push_back(d.runs[r]->label);
        if (!std::isnan(id)) parts.push_back("id " + std::to_string(static_cast<long long>(id)));
        if (cols.size() > 1 || parts.empty()) parts.push_back(cols[k]);
        l.label = join(parts, " ");
        double base = std::nan("");
        for (const auto& row : t.rows) {
          if (!std::isnan(id) && row[id_col] != id) continue;
          double v = row[ci];
          if (info[k].displacement) {
            if (std::isnan(base) && std::isfinite(v)) base = v;
            v -= std::isnan(base) ? 0.0 : base;
          }
          l.x.push_back(row[0]);
          l.y.push_back(v * info[k].scale);
        }
        if (!finite_any(l.y)) continue;
        if (info[k].displacement && o.columns.empty()) {  // by default only where the body moves
          double lo = INFINITY, hi = -INFINITY;
          for (double v : l.y)
            if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
          if (!(hi - lo > 1e-9)) continue;
        }
        s.lines.push_back(std::move(l));
      }
    }
  }
  if (s.lines.empty()) return s;  // no finite value: skipped by the caller

  // Times below a second in ms.
  // Times in ms where they stay below a second: on the x axis the plotted
  // span (a run resumed at 5 s still shows ms), on a y axis the values.
  auto time_unit = [](double size, std::string& unit) {
    if (unit != "s" || !(size < 1.0)) return 1.0;
    unit = "ms";
    return 1e3;
  };
  ColumnInfo xi = column_info(e.type, xcol);
  if (xcol == "t") xi.unit = "s";
  double x_lo = INFINITY, x_hi = -INFINITY;
  for (const auto& l : s.lines)
    for (double v : l.x)
      if (std::isfinite(v)) x_lo = std::min(x_lo, v), x_hi = std::max(x_hi, v);
  const double xs = time_unit(x_hi - x_lo, xi.unit);
  for (auto& l : s.lines)
    for (double& v : l.x) v *= xs;
  s.result.x.title = xcol + (xi.unit.empty() ? "" : " (" + xi.unit + ")");

  for (int a = 0; a < static_cast<int>(units.size()); ++a) {
    std::string unit = units[a];
    const double ys = time_unit(max_abs(s.lines, a), unit);
    for (auto& l : s.lines)
      if (l.axis == a)
        for (double& v : l.y) v *= ys;
    std::vector<std::string> names;
    std::set<std::string> quantities;
    for (std::size_t k = 0; k < cols.size(); ++k)
      if (axis[k] == a) {
        names.push_back(cols[k]);
        quantities.insert(info[k].quantity);
      }
    std::string title = join(names, ", ");
    if (quantities.size() == 1 && !quantities.begin()->empty()) {
      // "gas mass", not "gas mass mass"; "void fraction", not "void fraction void_fraction".
      std::string spoken = names.front();
      std::replace(spoken.begin(), spoken.end(), '_', ' ');
      const std::string& q = *quantities.begin();
      const bool echoes = names.size() == 1 && q.size() >= spoken.size() &&
                          q.compare(q.size() - spoken.size(), spoken.size(), spoken) == 0;
      title = echoes ? q : q + " " + title;
    }
    if (!unit.empty()) title += " (" + unit + ")";
    (a == 0 ? s.result.left : s.result.right).title = title;
  }
  return s;
}

// The step of 1, 2 or 5 x 10^k nearest to span / target (in log).
double nice_step(double span, double target) {
  const double raw = span / std::max(1.0, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double best = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (std::abs(std::log(m * mag / raw)) < std::abs(std::log(best / raw))) best = m * mag;
  return best;
}

std::string number(double v, int decimals, bool scientific) {
  char buf[64];
  if (scientific) std::snprintf(buf, sizeof buf, "%.*e", std::clamp(decimals, 0, 12), v);
  else std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 12), v);
  std::string t = buf;
  if (t.find_first_not_of("-0.e+") == std::string::npos) return "0";
  return t;
}

// Ticks at a nice step inside [lo, hi], labelled with the digits the step needs.
void make_ticks(AxisLayout& a, double target) {
  const double span = a.hi - a.lo;
  const double step = nice_step(span, target);
  const double m = std::max(std::abs(a.lo), std::abs(a.hi));
  const bool sci = m >= 1e6 || m < 1e-3;
  const int lead = static_cast<int>(std::floor(std::log10(step) + 1e-9));
  const int decimals = sci ? static_cast<int>(std::floor(std::log10(m) + 1e-9)) - lead : std::max(0, -lead);
  a.ticks.clear();
  a.labels.clear();
  const double first = std::ceil(a.lo / step - 1e-9);
  const double count = std::floor(a.hi / step + 1e-9) - first;
  if (!(count >= 0 && count < 200)) return;  // not finite, or no room for the digits: no ticks
  for (int i = 0; i <= static_cast<int>(count); ++i) {
    const double t = (first + i) * step;
    const double v = std::abs(t) < 1e-9 * step ? 0.0 : t;
    a.ticks.push_back(v);
    a.labels.push_back(number(v, decimals, sci));
  }
}

std::string plain(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Ranges (y padded by 5%, histograms from 0), an offset where the values
// vary in their 5th digit or beyond (absolute pressure, gas mass), ticks,
// and the legend in the corner with the least of the lines.
void lay_out(PlotSpec& s, int width, int height, int legend_font) {
  auto range = [&](int axis, bool x, double& lo, double& hi) {
    lo = INFINITY;
    hi = -INFINITY;
    for (const auto& l : s.lines)
      if (x || l.axis == axis)
        for (double v : x ? l.x : l.y)
          if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  };
  range(0, true, s.x.lo, s.x.hi);
  if (s.result.histogram) {  // the outer bin edges, and a little room
    const double pad = 0.02 * (s.bar_hi - s.bar_lo);
    s.x.lo = s.bar_lo - pad;
    s.x.hi = s.bar_hi + pad;
  }
  if (!(s.x.hi > s.x.lo)) {
    const double d = s.x.lo == 0 ? 1.0 : 0.05 * std::abs(s.x.lo);
    s.x.lo -= d;
    s.x.hi += d;
  }
  {  // ends within 2% of a tick snap out to it (0 .. 3.9998 ms -> 0 .. 4 ms)
    const double step = nice_step(s.x.hi - s.x.lo, width / 140.0), tol = 0.02 * (s.x.hi - s.x.lo);
    const double lo = std::floor(s.x.lo / step) * step, hi = std::ceil(s.x.hi / step) * step;
    if (s.x.lo - lo < tol) s.x.lo = lo;
    if (hi - s.x.hi < tol) s.x.hi = hi;
  }
  make_ticks(s.x, width / 140.0);
  for (int a = 0; a < 2; ++a) {
    AxisLayout& y = s.y[a];
    PlotAxis& pa = a == 0 ? s.result.left : s.result.right;
    if (pa.title.empty()) continue;
    range(a, false, y.lo, y.hi);
    if (!std::isfinite(y.lo)) y.lo = 0, y.hi = 1;
    const double span = y.hi - y.lo, m = std::max(std::abs(y.lo), std::abs(y.hi));
    if (!s.result.histogram && span > 0 && m / span > 1e4) {
      const double p = std::pow(10.0, std::ceil(std::log10(span)));
      const double offset = std::floor(y.lo / p) * p;
      for (auto& l : s.lines)
        if (l.axis == a)
          for (double& v : l.y) v -= offset;
      y.lo -= offset;
      y.hi -= offset;
      const auto paren = pa.title.rfind(" (");
      const std::string shift = " - " + plain(offset);
      if (paren != std::string::npos && pa.title.back() == ')') pa.title.insert(paren, shift);
      else pa.title += shift;
    }
    if (s.result.histogram) {
      y.lo = 0;
      y.hi = y.hi > 0 ? 1.08 * y.hi : 1.0;
    } else if (y.hi > y.lo) {
      const double pad = 0.05 * (y.hi - y.lo);
      y.lo -= pad;
      y.hi += pad;
    } else {
      const double d = y.lo == 0 ? 1.0 : 0.05 * std::abs(y.lo);
      y.lo -= d;
      y.hi += d;
    }
    make_ticks(y, height / 100.0);
  }
  if (s.lines.size() < 2) return;
  // The legend box as a fraction of the plot area, roughly.
  std::size_t longest = 0;
  for (const auto& l : s.lines) longest = std::max(longest, l.label.size());
  const double plot_w = 0.82 * width, plot_h = 0.78 * height;
  const double bw = std::min(0.6, (0.6 * legend_font * longest + 3.0 * legend_font) / plot_w);
  const double bh = std::min(0.8, (1.35 * legend_font * s.lines.size() + legend_font) / plot_h);
  // Corners in order of preference: top right, top left, bottom right, bottom left.
  const int corners[4][2] = {{2, 3}, {0, 3}, {2, 4}, {0, 4}};
  std::size_t best = 0, best_count = SIZE_MAX;
  for (std::size_t c = 0; c < 4; ++c) {
    const double u0 = corners[c][0] == 0 ? 0.0 : 1.0 - bw, v0 = corners[c][1] == 4 ? 0.0 : 1.0 - bh;
    std::size_t count = 0;
    for (const auto& l : s.lines) {
      const AxisLayout& y = s.y[l.axis];
      auto inside = [&](double x, double v) {
        const double u = (x - s.x.lo) / (s.x.hi - s.x.lo), w = (v - y.lo) / (y.hi - y.lo);
        return u >= u0 && u <= u0 + bw && w >= v0 && w <= v0 + bh;
      };
      for (std::size_t j = 0; j < l.x.size(); ++j) {
        if (s.bars) {  // the bar from 0 to its top
          for (int k = 0; k <= 8; ++k) count += inside(l.x[j], l.y[j] * k / 8.0);
          continue;
        }
        if (j + 1 == l.x.size()) {
          count += inside(l.x[j], l.y[j]);
          continue;
        }
        for (int k = 0; k < 16; ++k) {  // along the segment to the next point
          const double f = k / 16.0;
          count += inside(l.x[j] + f * (l.x[j + 1] - l.x[j]), l.y[j] + f * (l.y[j + 1] - l.y[j]));
        }
      }
    }
    if (count < best_count) best = c, best_count = count;
  }
  s.legend_inside = best_count == 0;
  s.legend_h = s.legend_inside ? corners[best][0] : 2;  // outside: right of the plot, at the top
  s.legend_v = s.legend_inside ? corners[best][1] : 3;
}

class ChartRenderer {
 public:
  ChartRenderer(int w, int h) : ctx_(make_offscreen_context(w, h)), k_(size_factor(w, h)) { ctx_->attach(window_, w, h); }

  void render(const PlotSpec& s, const fs::path& png) {
    const double k = k_;
    auto px = [&](double v) { return std::max(8, static_cast<int>(std::lround(v * k))); };
    ChartScene scene;
    vtkRenderer* ren = scene.renderer;
    vtkChartXY* chart = scene.chart;
    style_chart_title(chart, s.title, k);
    chart->SetBarWidthFraction(0.9f);
    chart->SetHiddenAxisBorder(px(45));  // room for the last x label on the right
    auto style = [&](vtkAxis* a, const std::string& title, const AxisLayout& lay) {
      style_chart_axis(a, title, lay.lo, lay.hi, lay.ticks, lay.labels, k);
    };
    style(chart->GetAxis(vtkAxis::BOTTOM), s.result.x.title, s.x);
    style(chart->GetAxis(vtkAxis::LEFT), s.result.left.title, s.y[0]);
    if (!s.result.right.title.empty()) {
      style(chart->GetAxis(vtkAxis::RIGHT), s.result.right.title, s.y[1]);
      chart->GetAxis(vtkAxis::RIGHT)->SetGridVisible(false);
    }

    for (std::size_t i = 0; i < s.lines.size(); ++i) {
      const Line& l = s.lines[i];
      vtkNew<vtkTable> table;
      vtkNew<vtkDoubleArray> x, y;
      x->SetName("x");
      y->SetName("y");
      for (std::size_t j = 0; j < l.x.size(); ++j) {
        x->InsertNextValue(l.x[j]);
        y->InsertNextValue(l.y[j]);
      }
      table->AddColumn(x);
      table->AddColumn(y);
      vtkPlot* p = chart->AddPlot(s.bars ? vtkChart::BAR : vtkChart::LINE);
      p->SetInputData(table, 0, 1);
      const unsigned char* c = kPalette[i % 10];
      p->SetColor(c[0], c[1], c[2], 255);
      p->SetWidth(s.bars ? 1.0f : static_cast<float>(std::max(2.0, 2.5 * k)));
      p->SetLabel(l.label);
      if (l.axis == 1) {
        p->GetPen()->SetLineType(vtkPen::DASH_LINE);
        chart->SetPlotCorner(p, 1);
      }
    }
    if (s.lines.size() > 1) {
      chart->SetShowLegend(true);
      chart->GetLegend()->SetLabelSize(px(17));
      chart->GetLegend()->SetSymbolWidth(px(30));
      chart->GetLegend()->SetHorizontalAlignment(s.legend_h);
      chart->GetLegend()->SetVerticalAlignment(s.legend_v);
      chart->GetLegend()->SetInline(s.legend_inside);
    }

    window_->AddRenderer(ren);
    window_->Render();
    write_window_png(window_, png.string(), "plot");
    window_->RemoveRenderer(ren);
  }

 private:
  std::unique_ptr<OffscreenContext> ctx_;
  vtkNew<vtkGenericOpenGLRenderWindow> window_;
  double k_;
};

}  // namespace

PlotRun plot_probes(const PlotOptions& o, std::ostream* log) {
  if (o.dirs.empty()) throw InputError("plot: no run folder given");
  if (o.width < 64 || o.height < 64 || o.width > 8192 || o.height > 8192)
    throw InputError("plot: --width/--height " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     ": expected whole numbers from 64 to 8192");
  if (!o.labels.empty() && o.labels.size() != o.dirs.size())
    throw InputError("plot: --labels has " + std::to_string(o.labels.size()) + " label(s) for " +
                     std::to_string(o.dirs.size()) + " run folder(s); give one per folder");
  if (!o.out.empty() && fs::path(o.out).extension() != ".png")
    throw InputError("plot: --out " + o.out + ": expected a file name ending in .png");

  std::vector<RunProbes> runs;
  for (std::size_t i = 0; i < o.dirs.size(); ++i) {
    RunProbes r;
    r.dir = o.dirs[i];
    r.probes = list_run_probes(r.dir);  // InputError for a missing folder
    r.label = o.labels.empty() ? folder_label(r.dir) : o.labels[i];
    runs.push_back(std::move(r));
  }

  std::vector<std::string> names;
  if (!o.probe.empty()) {
    for (const auto& r : runs)
      if (!r.find(o.probe))
        throw InputError("plot: --probe " + o.probe + ": " + r.dir + " has no such probe; its probes are: " + r.names());
    names.push_back(o.probe);
  } else {
    if (runs.front().probes.empty())
      throw InputError("plot: " + runs.front().dir + " has no probes (no [[probes]] in scene.resolved.toml, no probes/*.csv)");
    for (const auto& p : runs.front().probes) names.push_back(p.name);
    if (names.size() > 1 && (!o.out.empty() || !o.columns.empty()))
      throw InputError(std::string("plot: ") + (o.out.empty() ? "--columns" : "--out") + " needs --probe NAME: " +
                       runs.front().dir + " has " + std::to_string(names.size()) + " probes (" + runs.front().names() +
                       ")");
  }

  PlotRun result;
  std::vector<PlotSpec> specs;
  auto skip = [&](const std::string& name, const std::string& why) {
    result.skipped.push_back(name + ": " + why);
    if (log) *log << "ibdem: plot " << name << ": skipped, " << why << "\n";
  };
  for (const auto& name : names) {
    ProbeEntry e = *runs.front().find(name);
    std::string e_dir = runs.front().dir;
    for (const auto& r : runs)  // the type from a run whose scene lists the probe
      if (const ProbeEntry* re = r.find(name); e.type.empty() && re && !re->type.empty()) e = *re, e_dir = r.dir;
    ProbeData d;
    std::vector<std::string> notes;
    bool missing_elsewhere = false;
    for (const auto& r : runs) {
      const ProbeEntry* re = r.find(name);
      if (!re) {
        skip(name, "not a probe of " + r.dir);
        missing_elsewhere = true;
        break;
      }
      if (re->type != e.type && !re->type.empty())  // "": a CSV the scene does not list
        throw InputError("plot: probe " + name + " is a " + e.type + " in " + e_dir + " but a " + re->type + " in " +
                         r.dir + "; overlay probes of one type");
      const fs::path csv = fs::path(r.dir) / "probes" / (name + ".csv");
      if (!fs::is_regular_file(csv)) {
        notes.push_back(r.dir + " has no probes/" + name + ".csv (a summary-only probe, or the run wrote none)");
        continue;
      }
      ProbeTable t = read_probe_csv(csv.string());
      if (t.rows.empty()) {
        notes.push_back(csv.string() + " has no rows" +
                        (e.type == "velocity_histogram" ? " (the histogram is written when the run ends)" : ""));
        continue;
      }
      d.runs.push_back(&r);
      d.tables.push_back(std::move(t));
    }
    if (missing_elsewhere) continue;
    if (d.tables.empty()) {
      skip(name, join(notes, "; "));
      continue;
    }
    for (const auto& n : notes)
      if (log) *log << "ibdem: plot " << name << ": " << n << "; drawn without it\n";
    const bool hist = e.type == "velocity_histogram" ||
                      (e.type.empty() && d.tables.front().column("bin_lower") >= 0 &&
                       d.tables.front().column("fraction") >= 0);
    PlotSpec s = hist ? histogram_plot(name, e, d, o) : series_plot(name, e, d, o);
    if (s.lines.empty()) {
      skip(name, "no finite values in the columns drawn");
      continue;
    }
    s.result.probe = name;
    s.result.type = e.type;
    for (const auto& l : s.lines) (l.axis == 0 ? s.result.left : s.result.right).lines.push_back(l.label);
    const std::string kind = e.type.empty() ? "" : " (" + e.type + ")";
    s.title = !o.title.empty() ? o.title : name + kind + (runs.size() == 1 ? ": " + runs.front().label : "");
    s.result.png = !o.out.empty() ? o.out
                                  : (fs::path(runs.front().dir) / "renders" /
                                     ("plot_" + name + (runs.size() > 1 ? "_overlay" : "") + ".png"))
                                        .string();
    lay_out(s, o.width, o.height, std::max(8, static_cast<int>(std::lround(17.0 * size_factor(o.width, o.height)))));
    specs.push_back(std::move(s));
  }
  if (specs.empty()) return result;

  ChartRenderer renderer(o.width, o.height);
  for (auto& s : specs) {
    const auto t0 = std::chrono::steady_clock::now();
    const fs::path png(s.result.png);
    if (png.has_parent_path()) {
      std::error_code ec;
      fs::create_directories(png.parent_path(), ec);
      if (ec) throw RunError("plot: " + png.parent_path().string() + ": cannot create the folder: " + ec.message());
    }
    renderer.render(s, png);
    s.result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (log) {
      *log << "ibdem: plot " << s.result.probe << " -> " << s.result.png << " (" << s.lines.size()
           << (s.lines.size() == 1 ? " line" : " lines");
      if (s.lines.size() > 1) {
        std::vector<std::string> labels;
        for (const auto& l : s.lines) labels.push_back(l.label);
        *log << ": " << join(labels, ", ");
      }
      *log << "; x: " << s.result.x.title
           << "; y: " << s.result.left.title;
      if (!s.result.right.title.empty()) *log << "; right y: " << s.result.right.title;
      *log << "; " << s.result.seconds << " s)\n";
    }
    result.plots.push_back(s.result);
  }
  return result;
}

}  // namespace ibdem::render
