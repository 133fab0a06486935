#pragma once
// The colour maps of the frames (docs/rendering.md "What a frame shows").
// Gas fields use cool maps, particles warm ones, so the two never mix up.
#include <vtkLookupTable.h>
#include <vtkSmartPointer.h>

#include <string>

namespace ibdem::render {

// A gas field over [lo, hi]: void_fraction (dark blue -> pale yellow),
// pressure (dark teal -> white), speed (black -> blue -> pale cyan).
vtkSmartPointer<vtkLookupTable> field_lut(const std::string& field, double lo, double hi);
// Particle speed over [0, hi]: dark red -> orange -> pale yellow.
vtkSmartPointer<vtkLookupTable> particle_speed_lut(double hi);
// Initial height bands 0..bands-1: warm tones.
vtkSmartPointer<vtkLookupTable> band_lut(int bands);
// Materials 0..n-1: distinct colours (orange, green, magenta, red, ...).
vtkSmartPointer<vtkLookupTable> material_lut(int n);

// Gas cells inside bodies (alpha > 0.5).
inline constexpr double kMaskGrey[3] = {0.55, 0.55, 0.55};

}  // namespace ibdem::render
