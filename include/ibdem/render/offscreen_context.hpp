#pragma once
// A headless OpenGL context for VTK (docs/rendering.md): a vtkGeneric-
// OpenGLRenderWindow draws into it; no X server and no DISPLAY are used.
// Each executable links one back end: `ibdem` OSMesa
// (offscreen_context.cpp), `ibdem-render-egl` EGL surfaceless
// (egl_context.cpp). Only the render targets link OpenGL.
#include <memory>
#include <string>

class vtkGenericOpenGLRenderWindow;

namespace ibdem::render {

class OffscreenContext {
 public:
  virtual ~OffscreenContext() = default;
  virtual void make_current() = 0;
  // "OSMesa: <GL_RENDERER>, OpenGL <GL_VERSION>" or "EGL: ..." (after make_current).
  virtual std::string description() const = 0;
  // Connects the window to this context: its size, the make-current and
  // is-current requests, and VTK's one-time OpenGL initialisation.
  void attach(vtkGenericOpenGLRenderWindow* window, int width, int height);

 protected:
  // "<GL_RENDERER>, OpenGL <GL_VERSION>" of the current context.
  static std::string gl_strings();
};

// This executable's back end ("osmesa" or "egl") and its context of
// width x height pixels, made current; RunError if it cannot be made.
const char* offscreen_backend();
std::unique_ptr<OffscreenContext> make_offscreen_context(int width, int height);

// Reads back the window's colour buffer (RGB, the back buffer of the last
// Render) and writes it as a PNG; RunError naming `what` and the file if it
// cannot be written (window_png.cpp).
void write_window_png(vtkGenericOpenGLRenderWindow* window, const std::string& png, const std::string& what);

// The OpenGL entry points for VTK's GLEW (glx_shim.cpp): from the back end.
using GlProc = void (*)();
GlProc gl_proc_address(const char* name);

}  // namespace ibdem::render
