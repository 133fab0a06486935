// Frames rendered during a run on a background thread (frame_worker.hpp).
#include "ibdem/render/frame_worker.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>

#include "frame_renderer.hpp"
#include "ibdem/render/render_run.hpp"

namespace ibdem::render {

namespace fs = std::filesystem;

namespace {

// The parts of frame `index` as the run writes them (io/vtk_output.cpp).
SeriesFrame frame_files(const fs::path& dir, std::size_t index, double t) {
  SeriesFrame f;
  f.time = t;
  auto part = [&](const char* group, const char* ext) {
    char name[64];
    std::snprintf(name, sizeof name, "frames/%s_%06zu.%s", group, index, ext);
    return fs::exists(dir / name) ? std::string(name) : std::string();
  };
  f.particles = part("particles", "vtu");
  f.gas = part("gas", "vti");
  f.bodies = part("bodies", "vtp");
  return f;
}

}  // namespace

FrameWorker::FrameWorker(int width, int height) : width_(width), height_(height), thread_([this] { loop(); }) {}

FrameWorker::~FrameWorker() { finish(nullptr); }

void FrameWorker::push(const std::string& dir, std::size_t index, double t) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back({dir, index, t});
  }
  wake_.notify_one();
}

void FrameWorker::loop() {
  std::unique_ptr<FrameRenderer> renderer;  // made on this thread: its context is current here
  std::optional<FrameStyle> style;
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and nothing left
      job = queue_.front();
      queue_.pop_front();
    }
    const auto t0 = std::chrono::steady_clock::now();
    try {
      if (!style) style = frame_style(job.dir, {});
      if (!renderer) renderer = std::make_unique<FrameRenderer>(width_, height_);
      const fs::path out = fs::path(job.dir) / "renders";
      fs::create_directories(out);
      renderer->render(job.dir, frame_files(job.dir, job.index, job.t), *style, out / frame_png_name(job.index));
      ++rendered_;
      seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      out_dir_ = out.string();
    } catch (const std::exception& e) {
      errors_.push_back("frame " + std::to_string(job.index) + ": " + e.what());
    }
  }
}

void FrameWorker::finish(std::ostream* log) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
  if (!log) return;
  if (rendered_ > 0)
    *log << "ibdem: rendered " << rendered_ << " frame(s) into " << out_dir_ << " during the run ("
         << seconds_ / rendered_ << " s per frame on a background thread)\n";
  else if (errors_.empty())
    *log << "ibdem: [render] frames = true, but the run wrote no VTK frame to render ([output] interval = 0?)\n";
  for (const auto& e : errors_) *log << "ibdem: render: " << e << "\n";
}

}  // namespace ibdem::render
