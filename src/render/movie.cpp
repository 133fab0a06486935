// Movies of rendered frames (movie.hpp).
#include "movie.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOggTheoraWriter.h>
#include <vtkPNGReader.h>


#include "ibdem/util/error.hpp"
#include "process.hpp"

namespace ibdem::render {

namespace fs = std::filesystem;

void write_ogv(const std::vector<fs::path>& pngs, int fps, const fs::path& ogv) {
  if (pngs.empty()) throw RunError("movie: no frames to put in " + ogv.string());
  vtkNew<vtkPNGReader> reader;
  vtkNew<vtkOggTheoraWriter> w;
  w->SetInputConnection(reader->GetOutputPort());
  w->SetFileName(ogv.c_str());
  w->SetRate(fps);
  w->SetQuality(2);
  w->SubsamplingOff();  // 4:4:4 keeps the thin lines and small discs sharp
  int size[3] = {0, 0, 0};
  for (std::size_t i = 0; i < pngs.size(); ++i) {
    reader->SetFileName(pngs[i].c_str());
    reader->Update();
    int d[3];
    reader->GetOutput()->GetDimensions(d);
    if (reader->GetErrorCode() != 0 || d[0] < 1) throw RunError("movie: " + pngs[i].string() + ": cannot read the PNG");
    if (i == 0) {
      std::copy(d, d + 3, size);
      w->Start();
    } else if (d[0] != size[0] || d[1] != size[1]) {
      w->End();
      throw RunError("movie: " + pngs[i].string() + " is " + std::to_string(d[0]) + " x " + std::to_string(d[1]) +
                     " pixels, the first frame " + std::to_string(size[0]) + " x " + std::to_string(size[1]) +
                     "; render all frames at one size");
    }
    w->Write();
  }
  w->End();
  if (w->GetError() || !fs::is_regular_file(ogv) || fs::file_size(ogv) == 0)
    throw RunError("movie: cannot write " + ogv.string());
}

std::string find_ffmpeg() { return find_on_path("ffmpeg"); }

void write_mp4(const std::string& ffmpeg, const std::vector<fs::path>& pngs, int fps, const fs::path& mp4) {
  if (pngs.empty()) throw RunError("movie: no frames to put in " + mp4.string());
  // frame_NNNNNN.png, numbered on from the first: ffmpeg's image sequence.
  const std::string first = pngs.front().stem().string();
  const std::string number = first.substr(first.find('_') + 1);
  const fs::path log = mp4.string() + ".log";
  const int rc = run_process({ffmpeg, "-y", "-loglevel", "error", "-framerate", std::to_string(fps), "-start_number",
                              number, "-i", (pngs.front().parent_path() / "frame_%06d.png").string(), "-frames:v",
                              std::to_string(pngs.size()), "-vf", "scale=trunc(iw/2)*2:trunc(ih/2)*2", "-c:v",
                              "libx264", "-pix_fmt", "yuv420p", "-movflags", "+faststart", mp4.string()},
                             log.string());
  if (rc != 0 || !fs::is_regular_file(mp4))
    throw RunError("movie: ffmpeg failed (exit " + std::to_string(rc) + ") writing " + mp4.string() + "; see " +
                   log.string());
  fs::remove(log);
}

}  // namespace ibdem::render
