// The five GLX entry points that Debian's GLX build of GLEW asks for in
// glewInit (docs/rendering.md "The OSMesa/GLEW pitfall"). glewInit calls
// glXGetCurrentDisplay and gives up on a null display, then asks
// glXQueryVersion and glXGetClientString, and loads every entry point with
// glXGetProcAddressARB. These definitions live in the executable, so the
// dynamic linker binds GLEW to them before libGLX's; the entry points come
// from the back end (gl_proc_address). The display is a dummy that is never
// dereferenced. Exported with --export-dynamic-symbol (CMakeLists.txt).
#include <cstring>

#include "ibdem/render/offscreen_context.hpp"

extern "C" {
using IbdemGlProc = void (*)();
static char ibdem_dummy_display[64];
__attribute__((visibility("default"))) void* glXGetCurrentDisplay() { return ibdem_dummy_display; }
__attribute__((visibility("default"))) int glXQueryVersion(void*, int* major, int* minor) {
  if (major) *major = 1;
  if (minor) *minor = 4;
  return 1;
}
__attribute__((visibility("default"))) const char* glXGetClientString(void*, int) { return ""; }
// GLEW also loads glXGetCurrentDisplay through this loader (GLX 1.2 core);
// the other GLX names have no equivalent here and stay null.
__attribute__((visibility("default"))) IbdemGlProc glXGetProcAddressARB(const unsigned char* name) {
  const char* n = reinterpret_cast<const char*>(name);
  if (std::strncmp(n, "glX", 3) == 0) {
    if (std::strcmp(n, "glXGetCurrentDisplay") == 0) return reinterpret_cast<IbdemGlProc>(&glXGetCurrentDisplay);
    if (std::strcmp(n, "glXQueryVersion") == 0) return reinterpret_cast<IbdemGlProc>(&glXQueryVersion);
    if (std::strcmp(n, "glXGetClientString") == 0) return reinterpret_cast<IbdemGlProc>(&glXGetClientString);
    return nullptr;
  }
  return ibdem::render::gl_proc_address(n);
}
__attribute__((visibility("default"))) IbdemGlProc glXGetProcAddress(const unsigned char* name) {
  return glXGetProcAddressARB(name);
}
}
