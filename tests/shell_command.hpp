#pragma once
// Runs a shell command line for the tests of the crisp binary: its exit code and output.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace crisp::test {

struct CommandResult {
  int exit_code;    // -1 when the command did not exit normally (a signal)
  std::string out;  // what it printed on stdout (and stderr, if the line redirects it)
};

inline CommandResult runShell(const std::string& command_line) {
  FILE* pipe = popen(command_line.c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed: " + command_line};
  std::string out;
  std::array<char, 4096> buffer;
  while (std::size_t got = fread(buffer.data(), 1, buffer.size(), pipe))
    out.append(buffer.data(), got);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace crisp::test
