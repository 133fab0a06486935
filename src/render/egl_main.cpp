// ibdem-render-egl: `ibdem render --backend egl` (docs/rendering.md "The EGL
// back end"). A separate executable because `ibdem` links libOSMesa first,
// so the gl* calls that VTK makes directly bind to OSMesa; here they bind
// to glvnd's libOpenGL, which sends them to the current EGL context. Takes
// the arguments of `ibdem render` and gives its exit codes.
#include <iostream>
#include <string>
#include <vector>

#include "ibdem/render/render_run.hpp"
#include "ibdem/util/error.hpp"

int main(int argc, char** argv) {
  try {
    return ibdem::render::render_command(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const ibdem::InputError& e) {
    std::cerr << "ibdem: error: " << e.what() << "\n";
    return ibdem::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "ibdem: render failed: " << e.what() << "\n";
    return ibdem::kExitRunFailed;
  }
}
