// Finds what yaml-cpp 0.7 cannot parse in finite time (see yaml_text_check.hpp).
#include "crisp/presets/yaml_text_check.hpp"

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstring>

namespace crisp::presets {

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }
bool endsToken(const std::string& text, std::size_t i) {
  return i >= text.size() || isSpace(text[i]) || text[i] == '\n';
}
bool isFlowIndicator(char c) { return c == ',' || c == '[' || c == ']' || c == '{' || c == '}'; }
bool isTagChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 ||
         (c != '\0' && std::strchr("-#;/?:@&=+$_.~*'()!%", c) != nullptr);
}

// Past the name of the tag, anchor or alias at i, where the node it belongs to starts. A
// tag's name holds URI characters only, and yaml-cpp ends it at any other ("!a\"b\"," is the
// tag !a before the quoted "b"); verbatim tags are !<...>. An anchor's or an alias's name
// ends at a blank or a flow indicator (YAML 1.2: no , [ ] { } in one). So "!x," and "&a,"
// end in a ',' that starts a value (fuzz_preset: "!x," hung yaml-cpp).
std::size_t endOfProperty(const std::string& text, std::size_t i) {
  if (text[i] == '!' && i + 1 < text.size() && text[i + 1] == '<') {
    while (i < text.size() && text[i] != '>' && text[i] != '\n') ++i;
    return i < text.size() && text[i] == '>' ? i + 1 : i;
  }
  if (text[i] == '!') {
    for (++i; i < text.size() && isTagChar(text[i]);) ++i;
    return i;
  }
  for (++i; !endsToken(text, i) && !isFlowIndicator(text[i]);) ++i;
  return i;
}

}  // namespace

int blockCommaLine(const std::string& text) {
  int depth = 0;         // [ { nesting
  bool at_start = true;  // the next character starts a node (block context)
  // Inside [ ] and { }: the next character starts a node (after [ { , and a value's ':'),
  // and whether the token before was quoted or bracketed (a ':' right after it is a value).
  bool flow_start = false;
  bool after_json_node = false;
  int line = 1;
  int line_indent = 0;    // indentation of the current line
  int block_indent = -1;  // >= 0: inside a block scalar of lines indented more than this
  // yaml-cpp drops a UTF-8 byte order mark: "\xEF\xBB\xBF," is a ',' at the first column.
  const std::size_t text_start = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  std::size_t i = text_start;
  const auto newLine = [&] {
    ++line;
    ++i;
    std::size_t spaces = 0;
    while (i + spaces < text.size() && text[i + spaces] == ' ') ++spaces;
    line_indent = static_cast<int>(spaces);
    const bool blank =
        i + spaces >= text.size() || text[i + spaces] == '\n' || text[i + spaces] == '\r';
    if (block_indent >= 0 && !blank && line_indent <= block_indent) block_indent = -1;
    if (depth == 0) at_start = true;
  };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      newLine();
      continue;
    }
    if (block_indent < 0 && (i == text_start || text[i - 1] == '\n')) {
      // At a line's first column yaml-cpp takes '%' for a directive (the whole line; inside
      // [ ] it continues a plain scalar, "[a\n%]," is "a %", or is an error) and "---" or
      // "..." for a document marker (inside [ ] an error, so no flow stays open): "%x: ["
      // opens no list (fuzz_preset: a ',' after such a line hung yaml-cpp).
      if (c == '%' && depth == 0) {
        while (i < text.size() && text[i] != '\n') ++i;
        at_start = true;
        continue;
      }
      if ((text.compare(i, 3, "---") == 0 || text.compare(i, 3, "...") == 0) &&
          endsToken(text, i + 3)) {
        i += 3;
        depth = 0;
        at_start = true;
        continue;
      }
    }
    if (block_indent >= 0 || isSpace(c)) {  // block scalar text, or blanks
      ++i;
      continue;
    }
    if (c == '#' && (i == text_start || isSpace(text[i - 1]) || text[i - 1] == '\n')) {
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    // A quote opens a scalar only where a node starts: in "[m'], x" the ' is plain text.
    if ((c == '"' || c == '\'') && (depth > 0 ? flow_start : at_start)) {
      for (++i; i < text.size(); ++i) {
        if (text[i] == '\n') ++line;
        if (c == '"' && text[i] == '\\') {
          if (i + 1 < text.size() && text[i + 1] == '\n') ++line;
          ++i;
        } else if (text[i] == c) {
          if (c == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
            ++i;
          } else {
            break;
          }
        }
      }
      ++i;
      at_start = true;  // what follows a quoted scalar is a new token, not its text
      flow_start = false;
      after_json_node = true;
      continue;
    }
    if (depth > 0) {
      const bool json_value = after_json_node;
      after_json_node = false;
      if (c == '[' || c == '{' || c == ',') {
        if (c != ',') ++depth;
        flow_start = true;
      } else if (c == ']' || c == '}') {
        if (--depth == 0) at_start = true;  // as after a quote
        flow_start = false;
        after_json_node = true;
      } else if ((c == ':' || c == '?') &&
                 (endsToken(text, i + 1) || isFlowIndicator(text[i + 1]) ||
                  (c == ':' && json_value))) {
        flow_start = true;  // a key's value, or a complex key: a node follows
      } else if (flow_start && (c == '!' || c == '&')) {
        i = endOfProperty(text, i);  // a tag or an anchor: the node follows it
        continue;
      } else {
        flow_start = false;  // a plain scalar or an alias
      }
      ++i;
      continue;
    }
    if (!at_start) {
      // A plain scalar or a key: a new node starts after ": ".
      if (c == ':' && endsToken(text, i + 1)) at_start = true;
      ++i;
      continue;
    }
    if (c == ',') return line;
    if (c == '[' || c == '{') {
      ++depth;
      flow_start = true;
      ++i;
    } else if ((c == '-' || c == '?' || c == ':') && endsToken(text, i + 1)) {
      ++i;  // sequence entry, complex key, value: a node follows
    } else if (c == '!' || c == '&' || c == '*') {
      i = endOfProperty(text, i);  // tag, anchor or alias: a node may follow
    } else if (c == '|' || c == '>') {
      block_indent = line_indent;
      while (i < text.size() && text[i] != '\n') ++i;
    } else {
      at_start = false;  // a plain scalar
      ++i;
    }
  }
  return 0;
}

int nulByteLine(const std::string& text) {
  const std::size_t nul = text.find('\0');
  if (nul == std::string::npos) return 0;
  return 1 +
         static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(nul), '\n'));
}

YamlTextProblem findYamlTextProblem(const std::string& text) {
  if (const int line = nulByteLine(text); line > 0) return {line, kNulByteMessage};
  if (const int line = blockCommaLine(text); line > 0) return {line, kBlockCommaMessage};
  return {};
}

}  // namespace crisp::presets
