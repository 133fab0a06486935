#pragma once
// What a frame shows (docs/rendering.md "What a frame shows"): the run's
// [render] table from DIR/scene.resolved.toml, overridden by the command
// line, and the material names (index = the loader's material number).
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace ibdem::render {

struct FrameStyle {
  std::string color_by = "band";        // band | material | speed
  int bands = 4;
  std::string field = "void_fraction";  // void_fraction | pressure | speed | none
  int arrows = 4;                       // arrows averaged over N x N cells; 0 = none
  std::vector<std::string> materials;   // names by material index (empty: unknown)
  int up_axis = -1;                     // axis of -gravity (0, 1, 2); -1 = unknown
  int dimensions = 0;                   // [scene] dimensions; 0 = unknown (guessed from the data)
  std::optional<std::array<double, 6>> domain;  // [domain] lower/upper as x0, x1, y0, y1, z0, z1
  // 3-D frames.
  std::string view = "side";            // side | top | end | iso
  int section_axis = -1;                // 0, 1, 2; -1 = normal to the view
  std::optional<double> section_value;  // default: the domain centre
  bool all_particles = false;           // false: only those within a diameter of the section
};

// Command-line overrides; each unset one keeps the scene's value.
struct StyleOverrides {
  std::optional<std::string> color_by, field, view, section, particles;
  std::optional<int> arrows;
};

// The style of DIR's frames: defaults, then DIR/scene.resolved.toml (if
// there), then the overrides. Bad values: InputError naming the option or
// key and the allowed values.
FrameStyle frame_style(const std::string& dir, const StyleOverrides& o);

// The void fraction of the iso-line drawn on gas maps (the bubble outline).
inline constexpr double kBubbleVoidFraction = 0.8;

}  // namespace ibdem::render
