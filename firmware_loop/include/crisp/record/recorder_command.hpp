#pragma once
// What starts, saves and discards episodes: a key on the terminal or a line of a command
// file or pipe. Lines: start, save, discard, quit, and wait SECONDS (apply the next commands
// only after SECONDS of loop time, so that a command file is a deterministic script even when
// the simulation runs faster than real time). Blank lines and # comments are ignored.
#include <optional>
#include <stdexcept>
#include <string>

namespace crisp::record {

enum class CommandKind { kStart, kSave, kDiscard, kQuit, kWait };

struct RecorderCommand {
  CommandKind kind = CommandKind::kStart;
  double seconds = 0.0;  // kWait
};

class CommandError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Nothing for a blank or comment line; throws CommandError saying what was expected.
std::optional<RecorderCommand> parseCommandLine(const std::string& line);
// The terminal keys: r start, s save, d discard, q quit; nothing for any other key.
std::optional<RecorderCommand> commandForKey(char key);
const char* commandName(CommandKind kind);

}  // namespace crisp::record
