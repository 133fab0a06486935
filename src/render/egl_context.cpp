// The EGL back end of ibdem-render-egl (offscreen_context.hpp): Mesa's
// surfaceless platform (EGL_MESA_platform_surfaceless: no window system,
// no DRM device needed; llvmpipe here) with a pbuffer surface, so that
// VTK finds a default framebuffer to draw into and read back.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>

#include "ibdem/render/offscreen_context.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem::render {

namespace {

std::string egl_error(const char* what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04X", eglGetError());
  return std::string("EGL: ") + what + " (error " + code + ")";
}

class EglContext final : public OffscreenContext {
 public:
  EglContext(int width, int height) {
    const char* ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!ext || !std::strstr(ext, "EGL_MESA_platform_surfaceless"))
      throw RunError("EGL: the client has no EGL_MESA_platform_surfaceless (is Mesa's libegl-mesa0 installed?)");
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) throw RunError("EGL: no eglGetPlatformDisplayEXT");
    dpy_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (dpy_ == EGL_NO_DISPLAY || !eglInitialize(dpy_, &major, &minor))
      throw RunError(egl_error("cannot initialise the surfaceless display"));
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                     EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
                                     EGL_DEPTH_SIZE, 24, EGL_STENCIL_SIZE, 8, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    if (!eglChooseConfig(dpy_, config_attribs, &config, 1, &n) || n < 1)
      throw RunError(egl_error("no RGBA8 / depth 24 pbuffer config for desktop OpenGL"));
    const EGLint surface_attribs[] = {EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE};
    surface_ = eglCreatePbufferSurface(dpy_, config, surface_attribs);
    if (surface_ == EGL_NO_SURFACE) throw RunError(egl_error("cannot create the pbuffer surface"));
    if (!eglBindAPI(EGL_OPENGL_API)) throw RunError(egl_error("cannot bind desktop OpenGL"));
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 2,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    ctx_ = eglCreateContext(dpy_, config, EGL_NO_CONTEXT, context_attribs);
    if (ctx_ == EGL_NO_CONTEXT) throw RunError(egl_error("cannot create an OpenGL 3.2 core-profile context"));
    make_current();
  }
  ~EglContext() override {
    eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (ctx_ != EGL_NO_CONTEXT) eglDestroyContext(dpy_, ctx_);
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(dpy_, surface_);
    eglTerminate(dpy_);
  }

  void make_current() override {
    if (eglGetCurrentContext() == ctx_) return;
    if (!eglMakeCurrent(dpy_, surface_, surface_, ctx_)) throw RunError(egl_error("cannot make the context current"));
  }

  std::string description() const override {
    return "EGL surfaceless: " + gl_strings();
  }

 private:
  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLSurface surface_ = EGL_NO_SURFACE;
  EGLContext ctx_ = EGL_NO_CONTEXT;
};

}  // namespace

const char* offscreen_backend() { return "egl"; }

std::unique_ptr<OffscreenContext> make_offscreen_context(int width, int height) {
  return std::make_unique<EglContext>(width, height);
}

GlProc gl_proc_address(const char* name) { return reinterpret_cast<GlProc>(eglGetProcAddress(name)); }

}  // namespace ibdem::render
