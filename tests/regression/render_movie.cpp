// `ibdem render --movie` (docs/rendering.md "Movies"): every frame, then
// renders/movie.ogv (Ogg Theora through VTK) and, with ffmpeg on PATH,
// renders/movie.mp4 (H.264, yuv420p, even dimensions); without ffmpeg it
// says so and still writes the .ogv.
#include <catch2/catch.hpp>

#include <cstdio>

#include "render_images.hpp"

using namespace render_test;

namespace {

const fs::path& tiny() {
  static const fs::path dir = tiny_run_in("render_movie");
  return dir;
}

void check_ogv(const fs::path& ogv) {
  REQUIRE(fs::exists(ogv));
  const std::string bytes = slurp(ogv);
  CHECK(bytes.substr(0, 4) == "OggS");
  CHECK(bytes.size() > 20000);  // three 321 x 201 frames, 4:4:4, best quality (about 100 kB)
  CHECK(bytes.find("theora") != std::string::npos);
}

}  // namespace

TEST_CASE("render --movie writes every frame, movie.ogv and (with ffmpeg) movie.mp4", "[unit][render]") {
  const fs::path r = tiny() / "renders";
  fs::remove_all(r);
  REQUIRE(run("render " + tiny().string() + " --movie --width 321 --height 201 --fps 5", "render_movie/log.txt") == 0);
  INFO(slurp("render_movie/log.txt"));
  for (const char* f : {"frame_000000.png", "frame_000001.png", "frame_000002.png"}) CHECK(fs::exists(r / f));
  check_ogv(r / "movie.ogv");
  if (output_of("command -v ffmpeg").empty()) {
    CHECK(slurp("render_movie/log.txt").find("no ffmpeg on PATH") != std::string::npos);
    CHECK_FALSE(fs::exists(r / "movie.mp4"));
    return;
  }
  REQUIRE(fs::exists(r / "movie.mp4"));
  const std::string mp4 = slurp(r / "movie.mp4");
  CHECK(mp4.substr(4, 4) == "ftyp");
  if (output_of("command -v ffprobe").empty()) return;
  const std::string probe = output_of("ffprobe -v error -count_frames -show_entries "
                                      "stream=codec_name,width,height,pix_fmt,nb_read_frames,r_frame_rate -of compact " +
                                      (r / "movie.mp4").string());
  INFO(probe);
  CHECK(probe.find("codec_name=h264") != std::string::npos);
  CHECK(probe.find("width=320|height=200") != std::string::npos);  // even: the odd column and row dropped
  CHECK(probe.find("pix_fmt=yuv420p") != std::string::npos);
  CHECK(probe.find("r_frame_rate=5/1") != std::string::npos);
  CHECK(probe.find("nb_read_frames=3") != std::string::npos);
}

TEST_CASE("render --movie without ffmpeg on PATH: says so, writes the .ogv only", "[unit][render]") {
  const fs::path r = tiny() / "renders";
  fs::remove_all(r);
  fs::create_directories("render_movie/empty_path");
  REQUIRE(run("render " + tiny().string() + " --movie --width 320 --height 200", "render_movie/log_nopath.txt",
              "PATH=" + fs::absolute("render_movie/empty_path").string()) == 0);
  const std::string log = slurp("render_movie/log_nopath.txt");
  INFO(log);
  CHECK(log.find("no ffmpeg on PATH: no movie.mp4") != std::string::npos);
  check_ogv(r / "movie.ogv");
  CHECK_FALSE(fs::exists(r / "movie.mp4"));
}
