// YAML text to parameter entries: parsing, flattening nested keys to dotted names.
#include <map>

#include "preset_detail.hpp"

namespace crisp::presets::detail {

void fail(const std::string& source, int line, const std::string& message) {
  std::string where = source;
  if (line > 0) where += (where.empty() ? "line " : ":") + std::to_string(line);
  throw PresetError(where.empty() ? message : where + ": " + message);
}

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }
bool endsToken(const std::string& text, std::size_t i) {
  return i >= text.size() || isSpace(text[i]) || text[i] == '\n';
}

}  // namespace

// yaml-cpp 0.7 (Debian 12) never returns from a document with a ',' token outside [ ] and
// { } at its top (",", "&a ,", "# x\n,", "[1], x", "'x',"): it allocates until memory runs
// out. Outside flow collections a ',' that is not inside a plain scalar is not YAML, so this
// finds every such ',' before yaml-cpp does. It follows flow brackets, quotes, comments and
// block scalars; inside plain scalars a ',' is text.
void rejectBlockComma(const std::string& text, const std::string& source) {
  int depth = 0;         // [ { nesting
  bool at_start = true;  // the next character starts a node (block context)
  int line = 1;
  int line_indent = 0;    // indentation of the current line
  int block_indent = -1;  // >= 0: inside a block scalar of lines indented more than this
  std::size_t i = 0;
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
    if (block_indent >= 0 || isSpace(c)) {  // block scalar text, or blanks
      ++i;
      continue;
    }
    if (c == '#' && (i == 0 || isSpace(text[i - 1]) || text[i - 1] == '\n')) {
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    if ((c == '"' || c == '\'') && (depth > 0 || at_start)) {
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
      continue;
    }
    if (depth > 0) {
      if (c == '[' || c == '{') ++depth;
      if ((c == ']' || c == '}') && --depth == 0) at_start = true;  // as after a quote
      ++i;
      continue;
    }
    if (!at_start) {
      // A plain scalar or a key: a new node starts after ": ".
      if (c == ':' && endsToken(text, i + 1)) at_start = true;
      ++i;
      continue;
    }
    if (c == ',') {
      fail(source, line,
           "a ',' cannot start a value outside [ ] or { }; quote it (\",\") or remove it");
    }
    if (c == '[' || c == '{') {
      ++depth;
      ++i;
    } else if ((c == '-' || c == '?' || c == ':') && endsToken(text, i + 1)) {
      ++i;  // sequence entry, complex key, value: a node follows
    } else if (text.compare(i, 3, "---") == 0 && endsToken(text, i + 3)) {
      i += 3;
    } else if (c == '!' || c == '&' || c == '*') {
      while (!endsToken(text, i)) ++i;  // tag, anchor or alias: a node may follow
    } else if (c == '|' || c == '>') {
      block_indent = line_indent;
      while (i < text.size() && text[i] != '\n') ++i;
    } else {
      at_start = false;  // a plain scalar
      ++i;
    }
  }
}

YAML::Node parseYaml(const std::string& text, const std::string& source) {
  rejectBlockComma(text, source);
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    fail(source, e.mark.line + 1, "YAML syntax error: " + e.msg);
  }
  if (documents.size() > 1) {
    fail(source, 0,
         "holds " + std::to_string(documents.size()) +
             " YAML documents; a preset is one document (remove the '---' separators)");
  }
  return documents.empty() ? YAML::Node() : documents.front();
}

namespace {

void collect(const YAML::Node& map, const std::string& source, const std::string& prefix,
             std::vector<Entry>& entries, std::map<std::string, int>& lines) {
  for (const auto& item : map) {
    const int line = item.first.Mark().line + 1;
    if (!item.first.IsScalar()) fail(source, line, "a key must be a plain name");
    const std::string name =
        prefix.empty() ? item.first.Scalar() : prefix + "." + item.first.Scalar();
    if (item.second.IsMap()) {
      collect(item.second, source, name, entries, lines);
      continue;
    }
    const auto [previous, inserted] = lines.emplace(name, line);
    if (!inserted) {
      fail(source, line,
           name + " is given twice (lines " + std::to_string(previous->second) + " and " +
               std::to_string(line) + "); nested and dotted keys name the same parameter");
    }
    entries.push_back({name, item.second, line});
  }
}

}  // namespace

std::vector<Entry> flatten(const YAML::Node& map, const std::string& source,
                           const std::string& prefix) {
  std::vector<Entry> entries;
  std::map<std::string, int> lines;
  if (map.IsMap()) collect(map, source, prefix, entries, lines);
  return entries;
}

std::string withoutPrefix(const std::string& name, const std::string& prefix) {
  if (!prefix.empty() && name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0)
    return name.substr(prefix.size());
  return name;
}

}  // namespace crisp::presets::detail
