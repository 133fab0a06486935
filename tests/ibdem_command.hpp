#pragma once
// Running the real binary as a user would (IBDEM_BINARY, from
// tests/CMakeLists.txt): exit code and everything it printed.
#include <sys/wait.h>

#include <cstdio>
#include <string>

struct CommandResult {
  int code;
  std::string out;  // stdout and stderr
};

inline CommandResult run_ibdem(const std::string& args) {
  const std::string cmd = std::string(IBDEM_BINARY) + " " + args + " 2>&1";
  FILE* f = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, f)) out.append(buf, n);
  const int st = pclose(f);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

// A shell command line (bash -c), e.g. with a ulimit before the binary.
inline CommandResult run_ibdem_shell(const std::string& line) {
  std::string quoted;
  for (char c : line) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  FILE* f = popen(("bash -c '" + quoted + "' 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, f)) out.append(buf, n);
  const int st = pclose(f);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}
