#pragma once
// Movies of rendered frames (docs/rendering.md "Movies"): an Ogg Theora
// file through VTK, and an H.264 MP4 through ffmpeg when it is on PATH.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace ibdem::render {

// Writes `ogv` from the PNGs (in order, all of one size) at `fps` frames
// per second. RunError if a PNG cannot be read or the movie not written.
void write_ogv(const std::vector<std::filesystem::path>& pngs, int fps, const std::filesystem::path& ogv);

// The ffmpeg executable on PATH, or "" if there is none.
std::string find_ffmpeg();

// Runs ffmpeg on the PNGs (frame_NNNNNN.png of one folder, numbered on
// without gaps) to write `mp4` (H.264, yuv420p, even dimensions: an odd
// width or height loses its last column or row). RunError if ffmpeg fails
// (its output is then in mp4 + ".log").
void write_mp4(const std::string& ffmpeg, const std::vector<std::filesystem::path>& pngs, int fps,
               const std::filesystem::path& mp4);

}  // namespace ibdem::render
