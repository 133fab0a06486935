// OSMesa context for vtkGenericOpenGLRenderWindow, and the three GLX entry
// points that Debian's GLX build of GLEW asks for in glewInit
// (docs/rendering.md "The OSMesa/GLEW pitfall").
#include "ibdem/render/offscreen_context.hpp"

#include <GL/osmesa.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkWindowToImageFilter.h>

#include <cstring>
#include <filesystem>
#include <vector>

#include "ibdem/util/error.hpp"

// glewInit (GLX build) calls glXGetCurrentDisplay and gives up on a null
// display, then asks glXQueryVersion and glXGetClientString, and loads
// every entry point with glXGetProcAddressARB. These definitions live in
// the executable, so the dynamic linker binds GLEW to them before libGLX's;
// the entry points come from OSMesa. The display is a dummy that is never
// dereferenced. Exported with --export-dynamic-symbol (CMakeLists.txt).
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
// the other GLX names have no OSMesa equivalent and stay null.
__attribute__((visibility("default"))) IbdemGlProc glXGetProcAddressARB(const unsigned char* name) {
  const char* n = reinterpret_cast<const char*>(name);
  if (std::strncmp(n, "glX", 3) == 0) {
    if (std::strcmp(n, "glXGetCurrentDisplay") == 0) return reinterpret_cast<IbdemGlProc>(&glXGetCurrentDisplay);
    if (std::strcmp(n, "glXQueryVersion") == 0) return reinterpret_cast<IbdemGlProc>(&glXQueryVersion);
    if (std::strcmp(n, "glXGetClientString") == 0) return reinterpret_cast<IbdemGlProc>(&glXGetClientString);
    return nullptr;
  }
  return reinterpret_cast<IbdemGlProc>(OSMesaGetProcAddress(n));
}
__attribute__((visibility("default"))) IbdemGlProc glXGetProcAddress(const unsigned char* name) {
  return glXGetProcAddressARB(name);
}
}

namespace ibdem::render {

struct OffscreenContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;
  vtkNew<vtkCallbackCommand> on_make_current;
};

OffscreenContext::OffscreenContext(int width, int height) : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                         OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 2, 0};
  impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->ctx)
    throw RunError("OSMesa: cannot create an OpenGL 3.2 core-profile context (is libosmesa6 from Mesa installed?)");
  impl_->buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
  make_current();
}

OffscreenContext::~OffscreenContext() {
  if (impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

void OffscreenContext::make_current() {
  if (OSMesaGetCurrentContext() == impl_->ctx) return;
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw RunError("OSMesa: cannot make the context current");
}

void OffscreenContext::attach(vtkGenericOpenGLRenderWindow* w) {
  impl_->on_make_current->SetClientData(this);
  impl_->on_make_current->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<OffscreenContext*>(self)->make_current();
  });
  w->AddObserver(vtkCommand::WindowMakeCurrentEvent, impl_->on_make_current);
  w->SetSize(width_, height_);
  w->SetOffScreenRendering(true);
  w->SetMultiSamples(0);
  w->SetIsDirect(true);
  w->SetSupportsOpenGL(true);
  w->SetIsCurrent(true);
  w->SetReadyForRendering(true);
  w->SetMapped(1);
  make_current();
}

std::string OffscreenContext::description() const {
  using GetString = const unsigned char* (*)(unsigned int);
  auto gs = reinterpret_cast<GetString>(OSMesaGetProcAddress("glGetString"));
  auto str = [&](unsigned int e) {
    const unsigned char* s = gs ? gs(e) : nullptr;
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return "OSMesa: " + str(0x1F01 /*GL_RENDERER*/) + ", OpenGL " + str(0x1F02 /*GL_VERSION*/);
}

void write_window_png(vtkGenericOpenGLRenderWindow* window, const std::string& png, const std::string& what) {
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(png.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  if (writer->GetErrorCode() != 0 || !std::filesystem::is_regular_file(png))
    throw RunError(what + ": " + png + ": cannot write the PNG");
}

}  // namespace ibdem::render
