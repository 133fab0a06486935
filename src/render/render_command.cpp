// `ibdem render` as a command (render_run.hpp): here, or through the EGL
// executable beside this one.
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "ibdem/render/offscreen_context.hpp"
#include "ibdem/render/render_run.hpp"
#include "ibdem/util/error.hpp"
#include "process.hpp"

namespace ibdem::render {

namespace fs = std::filesystem;

int run_egl_helper(const std::vector<std::string>& args) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path helper = self.parent_path() / "ibdem-render-egl";
  if (ec || access(helper.c_str(), X_OK) != 0)
    throw InputError("render: --backend egl: " + helper.string() +
                     " not found (it is built beside ibdem when libEGL and libOpenGL are installed; "
                     "use --backend osmesa)");
  std::vector<std::string> argv = {helper.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  std::cout.flush();
  return run_process(argv);
}

int render_command(const std::vector<std::string>& args) {
  const RenderOptions o = parse_render_args(args);
  if (o.backend != offscreen_backend()) {
    if (o.backend == "egl") return run_egl_helper(args);
    throw InputError("render: --backend " + o.backend + ": this executable draws with " + offscreen_backend() +
                     "; run `ibdem render` for " + o.backend);
  }
  const auto frames = render_run(o, &std::cout);
  std::cout << "ibdem: rendered " << frames.size() << " frame(s) into " << o.dir << "/renders\n";
  return kExitDone;
}

}  // namespace ibdem::render
