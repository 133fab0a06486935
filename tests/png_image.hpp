#pragma once
// A PNG read back as RGB pixels (vtkPNGReader), for tests of rendered
// images. Rows run bottom-up as VTK stores them: pixel (x, y) with y = 0 at
// the bottom of the picture.
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace ibdem::test {

struct PngImage {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;  // 3 bytes per pixel

  const unsigned char* at(int x, int y) const { return &rgb[3 * (static_cast<std::size_t>(y) * width + x)]; }
};

inline PngImage read_png_image(const std::string& path) {
  vtkNew<vtkPNGReader> r;
  r->SetFileName(path.c_str());
  r->Update();
  vtkImageData* img = r->GetOutput();
  PngImage px;
  int dims[3];
  img->GetDimensions(dims);
  px.width = dims[0];
  px.height = dims[1];
  const int nc = img->GetNumberOfScalarComponents();
  const auto* data = static_cast<const unsigned char*>(img->GetScalarPointer());
  if (!data) return px;
  for (long i = 0; i < static_cast<long>(px.width) * px.height; ++i)
    for (int c = 0; c < 3; ++c) px.rgb.push_back(data[i * nc + std::min(c, nc - 1)]);
  return px;
}

}  // namespace ibdem::test
