#include "crisp/record/recorder_command.hpp"

#include <cmath>
#include <sstream>

namespace crisp::record {

std::optional<RecorderCommand> parseCommandLine(const std::string& line) {
  std::istringstream words(line.substr(0, line.find('#')));
  std::string word;
  if (!(words >> word)) return std::nullopt;
  RecorderCommand command;
  if (word == "start") {
    command.kind = CommandKind::kStart;
  } else if (word == "save") {
    command.kind = CommandKind::kSave;
  } else if (word == "discard") {
    command.kind = CommandKind::kDiscard;
  } else if (word == "quit") {
    command.kind = CommandKind::kQuit;
  } else if (word == "wait") {
    command.kind = CommandKind::kWait;
    std::string value;
    if (!(words >> value)) throw CommandError("'wait' needs SECONDS of loop time (e.g. wait 2.5)");
    try {
      std::size_t used = 0;
      command.seconds = std::stod(value, &used);
      if (used != value.size() || !std::isfinite(command.seconds) || command.seconds < 0.0)
        throw CommandError("");
    } catch (const std::exception&) {
      throw CommandError("'wait " + value + "': SECONDS must be a number >= 0");
    }
  } else {
    throw CommandError("'" + word +
                       "' is not a command (start, save, discard, quit, wait SECONDS)");
  }
  std::string extra;
  if (words >> extra) throw CommandError("'" + line + "': unexpected '" + extra + "'");
  return command;
}

std::optional<RecorderCommand> commandForKey(char key) {
  switch (key) {
    case 'r':
      return RecorderCommand{CommandKind::kStart};
    case 's':
      return RecorderCommand{CommandKind::kSave};
    case 'd':
      return RecorderCommand{CommandKind::kDiscard};
    case 'q':
      return RecorderCommand{CommandKind::kQuit};
    default:
      return std::nullopt;
  }
}

const char* commandName(CommandKind kind) {
  switch (kind) {
    case CommandKind::kStart:
      return "start";
    case CommandKind::kSave:
      return "save";
    case CommandKind::kDiscard:
      return "discard";
    case CommandKind::kQuit:
      return "quit";
    case CommandKind::kWait:
      return "wait";
  }
  return "?";
}

}  // namespace crisp::record
