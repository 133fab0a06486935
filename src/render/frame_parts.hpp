#pragma once
// The pieces a frame is built from (frame_renderer.cpp): the sidebar on the
// right (colour bars, legends, labels, the length scale), the gas section
// and the particles.
#include <vtkSmartPointer.h>

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "ibdem/render/frame_style.hpp"

class vtkDataSet;
class vtkImageData;
class vtkLookupTable;
class vtkRenderer;

namespace ibdem::render {

// The right column of the frame (x from kLeft to 0.99 of the width): items
// stacked from the top; colour bars share the height the others leave.
class Sidebar {
 public:
  static constexpr double kLeft = 0.87;
  Sidebar(int width, int height);
  void bar(vtkLookupTable* lut, const std::string& title, const char* format);
  void legend(const std::vector<std::string>& names, const std::vector<std::array<double, 3>>& colours);
  void text(const std::string& lines, int line_count);
  // A bar of a round length near a fifth of `domain_width` (m), at most
  // the column's width; `pixels_per_metre` of the (parallel) camera.
  void scale(double pixels_per_metre, double domain_width);
  void place(vtkRenderer* ren) const;
  int font_size() const { return font_; }

 private:
  struct Item {
    int pixels;  // 0: a share of what is left
    std::function<void(vtkRenderer*, int x, int y, int w, int h)> draw;  // pixels, y from the bottom
  };
  std::vector<Item> items_;
  int w_, h_, font_;
};

// A flat gas section (a vtkImageData one cell thick along some axis, with the
// run's cell arrays): the style's field with grey body cells (alpha > 0.5),
// the iso-line void_fraction = kBubbleVoidFraction and the arrows of the mean
// gas velocity over N x N cells. `lift` moves lines and arrows toward the
// camera; `flat_arrows`: 2-D arrows (else 3-D ones).
void add_gas(vtkRenderer* ren, vtkImageData* section, const FrameStyle& st, const double lift[3], bool flat_arrows,
             Sidebar& side);

// Particles as instanced discs (2-D) or spheres, to scale (array diameter),
// coloured by band, material (with a legend) or speed (with a colour bar).
void add_particles(vtkRenderer* ren, vtkDataSet* particles, const FrameStyle& st, bool two_d, Sidebar& side);

// Sets a 2-D actor's text property to the frame's look (size, no italics).
void frame_text(vtkRenderer* ren, const std::string& s, int x, int y, int size);

}  // namespace ibdem::render
