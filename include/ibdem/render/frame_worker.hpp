#pragma once
// Frames rendered while `ibdem run` goes on ([render] frames = true): the
// run loop's on_frame hook queues each new frame; one background thread,
// with its own OpenGL context, renders them into DIR/renders/ in order.
// The simulation never waits for it; finish() (or the destructor) waits
// until every queued frame is written, so an interrupted or failed run
// still gets the frames it wrote.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <iosfwd>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace ibdem::render {

class FrameWorker {
 public:
  FrameWorker(int width = 1280, int height = 720);
  ~FrameWorker();  // finish(nullptr)
  FrameWorker(const FrameWorker&) = delete;
  FrameWorker& operator=(const FrameWorker&) = delete;

  // Queues frame `index` (time t) of the run in `dir`; returns at once.
  void push(const std::string& dir, std::size_t index, double t);
  // Renders what is queued, stops the thread; a summary line (frames, mean
  // time per frame) and any failures go to `log` if given.
  void finish(std::ostream* log);

 private:
  struct Job {
    std::string dir;
    std::size_t index;
    double t;
  };
  void loop();

  int width_, height_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> queue_;
  bool stopping_ = false;
  std::thread thread_;
  // Written by the worker thread, read after join.
  std::size_t rendered_ = 0;
  double seconds_ = 0;
  std::vector<std::string> errors_;
  std::string out_dir_;
};

}  // namespace ibdem::render
