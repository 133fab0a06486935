#pragma once
// Draws one frame of a run (its particles, gas and bodies files) into a PNG
// on this executable's offscreen context (docs/rendering.md).
#include <filesystem>
#include <memory>
#include <string>

#include "ibdem/render/frame_style.hpp"
#include "ibdem/render/render_run.hpp"

class vtkGenericOpenGLRenderWindow;

namespace ibdem::render {

class OffscreenContext;

class FrameRenderer {
 public:
  FrameRenderer(int width, int height);
  ~FrameRenderer();
  // Bad files or options (e.g. a section outside the domain): InputError;
  // a PNG that cannot be written: RunError.
  void render(const std::filesystem::path& dir, const SeriesFrame& f, const FrameStyle& st,
              const std::filesystem::path& png);
  std::string description() const;

 private:
  std::unique_ptr<OffscreenContext> ctx_;
  vtkGenericOpenGLRenderWindow* window_;
  int w_, h_;
};

}  // namespace ibdem::render
