#pragma once
// The resolved scene as text (scene.resolved.toml, a checkpoint's
// run/scene): every float in its shortest round-trip form.
#include <string>

namespace ibdem {

// `toml` with each float literal outside strings and comments rewritten in
// the fewest digits that read back to the same double (toml++ writes 17:
// 0.10000000000000001 becomes 0.1); integers, strings and comments as they
// are. Idempotent, so two texts compare equal exactly when their values do.
std::string with_shortest_floats(const std::string& toml);

}  // namespace ibdem
