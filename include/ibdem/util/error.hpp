#pragma once
// The two ways a command fails (interface: exit codes).
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace ibdem {

// Bad input (scene, geometry, options): exit code 2. The message names the
// file, the key or line, what is wrong and what would be right.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The run failed (non-finite values, instability, I/O): exit code 1.
struct RunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// " (the system's reason)" of the last failed system call, for a message
// about a write that failed; "" if the system gave none.
inline std::string os_reason() { return errno ? std::string(" (") + std::strerror(errno) + ")" : std::string(); }

// Ctrl-C or SIGTERM in a phase that cannot be kept (settling): exit 130.
struct Interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitDone = 0;
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInterrupted = 130;

}  // namespace ibdem
