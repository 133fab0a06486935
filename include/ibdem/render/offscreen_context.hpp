#pragma once
// A headless OpenGL context for VTK (docs/rendering.md): an OSMesa context
// (core profile 3.2 or later) that a vtkGenericOpenGLRenderWindow draws
// into. No X server and no DISPLAY are used. Only this library target
// (ibdem_render) links OpenGL; the simulation core does not.
#include <memory>
#include <string>

class vtkGenericOpenGLRenderWindow;

namespace ibdem::render {

class OffscreenContext {
 public:
  // Creates the context and its colour buffer of width x height pixels;
  // throws RunError if OSMesa cannot make a core-profile 3.2+ context.
  OffscreenContext(int width, int height);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  void make_current();
  // Connects the window to this context: its size, the make-current and
  // is-current requests, and VTK's one-time OpenGL initialisation.
  void attach(vtkGenericOpenGLRenderWindow* window);
  // "OSMesa: <GL_RENDERER>, OpenGL <GL_VERSION>" (after the first make_current).
  std::string description() const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_;
};

// Reads back the window's colour buffer (RGB, the back buffer of the last
// Render) and writes it as a PNG; RunError naming `what` and the file if it
// cannot be written.
void write_window_png(vtkGenericOpenGLRenderWindow* window, const std::string& png, const std::string& what);

}  // namespace ibdem::render
