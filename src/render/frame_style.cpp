// The frame style: [render] of DIR/scene.resolved.toml plus command-line
// overrides (frame_style.hpp).
#include "ibdem/render/frame_style.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "ibdem/util/error.hpp"

namespace ibdem::render {

namespace {

namespace fs = std::filesystem;

// `what` must be one of `allowed`; else InputError naming `where`.
void one_of(const std::string& where, const std::string& what, const std::vector<std::string>& allowed) {
  for (const auto& a : allowed)
    if (a == what) return;
  std::string list;
  for (std::size_t i = 0; i < allowed.size(); ++i)
    list += (i == 0 ? "" : i + 1 == allowed.size() ? " or " : ", ") + allowed[i];
  throw InputError("render: " + where + " " + what + ": expected " + list);
}

const std::vector<std::string> kColorBy = {"band", "material", "speed"};
const std::vector<std::string> kField = {"void_fraction", "pressure", "speed", "none"};
const std::vector<std::string> kView = {"side", "top", "end", "iso"};

// --section x|y|z[=VALUE]
void parse_section(const std::string& s, FrameStyle& st) {
  const std::string bad = "render: --section " + s + ": expected x, y or z, optionally =VALUE in m (e.g. y=0.002)";
  if (s.empty() || (s[0] != 'x' && s[0] != 'y' && s[0] != 'z') || (s.size() > 1 && s[1] != '='))
    throw InputError(bad);
  st.section_axis = s[0] - 'x';
  if (s.size() > 1) {
    const std::string v = s.substr(2);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(x)) throw InputError(bad);
    st.section_value = x;
  }
}

void read_scene(const fs::path& file, FrameStyle& st) {
  toml::table t;
  try {
    t = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw InputError("render: " + file.string() + ": " + std::string(e.description()));
  }
  const std::string where = file.string() + " [render]";
  if (const auto* r = t["render"].as_table()) {
    if (auto v = (*r)["color_by"].value<std::string>()) st.color_by = *v;
    if (auto v = (*r)["field"].value<std::string>()) st.field = *v;
    if (auto v = (*r)["bands"].value<int64_t>()) st.bands = static_cast<int>(*v);
    if (auto v = (*r)["arrows"].value<int64_t>()) st.arrows = static_cast<int>(*v);
    one_of(where + " color_by =", st.color_by, kColorBy);
    one_of(where + " field =", st.field, kField);
    if (st.bands < 1 || st.bands > 1000 || st.arrows < 0 || st.arrows > 1000)
      throw InputError("render: " + where + ": bands must be 1 to 1000 and arrows 0 to 1000");
  }
  // The loader numbers materials in the order toml++ iterates [materials]
  // (by name); the same iteration here gives the same numbers.
  if (const auto* m = t["materials"].as_table())
    for (auto&& [k, v] : *m) st.materials.emplace_back(k.str());
  st.dimensions = static_cast<int>(t["scene"]["dimensions"].value<int64_t>().value_or(0));
  const auto* lo = t["domain"]["lower"].as_array();
  const auto* hi = t["domain"]["upper"].as_array();
  if (lo && hi && lo->size() == hi->size() && lo->size() >= 2 && lo->size() <= 3) {
    std::array<double, 6> b{};
    for (std::size_t k = 0; k < lo->size(); ++k) {
      b[2 * k] = (*lo)[k].value<double>().value_or(0.0);
      b[2 * k + 1] = (*hi)[k].value<double>().value_or(0.0);
    }
    st.domain = b;
  }
  if (const auto* g = t["domain"]["gravity"].as_array()) {
    double best = 0;
    for (std::size_t k = 0; k < g->size() && k < 3; ++k) {
      const double x = (*g)[k].value<double>().value_or(0.0);
      if (std::abs(x) > best) {
        best = std::abs(x);
        st.up_axis = static_cast<int>(k);
      }
    }
  }
}

}  // namespace

FrameStyle frame_style(const std::string& dir, const StyleOverrides& o) {
  FrameStyle st;
  const fs::path file = fs::path(dir) / "scene.resolved.toml";
  if (fs::is_regular_file(file)) read_scene(file, st);
  if (o.color_by) one_of("--color-by", *o.color_by, kColorBy), st.color_by = *o.color_by;
  if (o.field) one_of("--field", *o.field, kField), st.field = *o.field;
  if (o.arrows) {
    if (*o.arrows < 0 || *o.arrows > 1000)
      throw InputError("render: --arrows " + std::to_string(*o.arrows) + ": expected a whole number from 0 to 1000");
    st.arrows = *o.arrows;
  }
  if (o.view) one_of("--view", *o.view, kView), st.view = *o.view;
  if (o.section) parse_section(*o.section, st);
  if (o.particles) one_of("--particles", *o.particles, {"near", "all"}), st.all_particles = *o.particles == "all";
  return st;
}

}  // namespace ibdem::render
