// The OSMesa back end of `ibdem` (offscreen_context.hpp): an OSMesa
// core-profile context drawing into a buffer in memory.
#include "ibdem/render/offscreen_context.hpp"

#include <GL/osmesa.h>

#include <vector>

#include "ibdem/util/error.hpp"

namespace ibdem::render {

namespace {

class OsmesaContext final : public OffscreenContext {
 public:
  OsmesaContext(int width, int height) : width_(width), height_(height) {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                           OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                           OSMESA_CONTEXT_MINOR_VERSION, 2, 0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_)
      throw RunError("OSMesa: cannot create an OpenGL 3.2 core-profile context (is libosmesa6 from Mesa installed?)");
    buffer_.assign(static_cast<std::size_t>(width) * height * 4, 0);
    make_current();
  }
  ~OsmesaContext() override { OSMesaDestroyContext(ctx_); }

  void make_current() override {
    if (OSMesaGetCurrentContext() == ctx_) return;
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
      throw RunError("OSMesa: cannot make the context current");
  }

  std::string description() const override {
    return "OSMesa: " + gl_strings();
  }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_;
  int width_, height_;
};

}  // namespace

const char* offscreen_backend() { return "osmesa"; }

std::unique_ptr<OffscreenContext> make_offscreen_context(int width, int height) {
  return std::make_unique<OsmesaContext>(width, height);
}

GlProc gl_proc_address(const char* name) { return reinterpret_cast<GlProc>(OSMesaGetProcAddress(name)); }

}  // namespace ibdem::render
