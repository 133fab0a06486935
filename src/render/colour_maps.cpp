// Colour maps (colour_maps.hpp): piecewise-linear ramps and palettes.
#include "colour_maps.hpp"

#include <initializer_list>

namespace ibdem::render {

namespace {

struct Stop {
  double f, r, g, b;
};

vtkSmartPointer<vtkLookupTable> ramp(std::initializer_list<Stop> stops, double lo, double hi) {
  const std::vector<Stop> s(stops);
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  const int n = 256;
  lut->SetNumberOfTableValues(n);
  lut->SetTableRange(lo, hi > lo ? hi : lo + 1e-12);
  for (int i = 0; i < n; ++i) {
    const double f = static_cast<double>(i) / (n - 1);
    std::size_t k = 0;
    while (k + 2 < s.size() && f > s[k + 1].f) ++k;
    const double w = (f - s[k].f) / (s[k + 1].f - s[k].f);
    lut->SetTableValue(i, s[k].r + w * (s[k + 1].r - s[k].r), s[k].g + w * (s[k + 1].g - s[k].g),
                       s[k].b + w * (s[k + 1].b - s[k].b), 1.0);
  }
  return lut;
}

template <std::size_t N>
vtkSmartPointer<vtkLookupTable> palette(const double (&c)[N][3], int n) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetNumberOfTableValues(n);
  lut->SetTableRange(-0.5, n - 0.5);
  for (int i = 0; i < n; ++i) lut->SetTableValue(i, c[i % N][0], c[i % N][1], c[i % N][2], 1.0);
  return lut;
}

}  // namespace

vtkSmartPointer<vtkLookupTable> field_lut(const std::string& field, double lo, double hi) {
  if (field == "pressure")
    return ramp({{0.0, 0.02, 0.16, 0.22}, {0.5, 0.20, 0.55, 0.60}, {1.0, 0.92, 0.97, 1.00}}, lo, hi);
  if (field == "speed")
    return ramp({{0.0, 0.02, 0.02, 0.08}, {0.4, 0.10, 0.25, 0.75}, {1.0, 0.75, 0.95, 1.00}}, lo, hi);
  return ramp({{0.0, 0.03, 0.06, 0.30}, {0.35, 0.10, 0.35, 0.70}, {0.7, 0.45, 0.75, 0.90}, {1.0, 1.00, 0.97, 0.75}},
              lo, hi);
}

vtkSmartPointer<vtkLookupTable> particle_speed_lut(double hi) {
  return ramp({{0.0, 0.40, 0.02, 0.02}, {0.5, 0.95, 0.45, 0.05}, {1.0, 1.00, 0.95, 0.60}}, 0.0, hi);
}

vtkSmartPointer<vtkLookupTable> band_lut(int bands) {
  static const double c[][3] = {{0.85, 0.30, 0.10}, {0.98, 0.72, 0.20}, {0.60, 0.15, 0.15},
                                {0.95, 0.55, 0.60}, {0.55, 0.35, 0.15}, {0.90, 0.90, 0.90}};
  return palette(c, bands);
}

vtkSmartPointer<vtkLookupTable> material_lut(int n) {
  static const double c[][3] = {{0.95, 0.55, 0.10}, {0.30, 0.80, 0.30}, {0.85, 0.30, 0.80}, {0.85, 0.12, 0.12},
                                {0.95, 0.95, 0.95}, {0.60, 0.40, 0.20}, {0.98, 0.85, 0.30}, {0.50, 0.50, 0.95}};
  return palette(c, n);
}

}  // namespace ibdem::render
