#pragma once
// A check every YAML reader of crisp runs on the text before yaml-cpp sees it.
//
// yaml-cpp 0.7 (Debian 12) never returns from a document with a ',' token outside [ ] and
// { } at its top (",", "&a ,", "# x\n,", "[1], x", "'x',"): it allocates until memory runs
// out. Outside flow collections a ',' that is not inside a plain scalar is not YAML, so the
// check finds every such ',' first, including one right after a tag or an anchor ("!x,",
// "&a,"). It follows flow brackets, quotes, comments, block scalars, tags and anchors; inside
// plain scalars a ',' is text, and so is a quote ("[m'], x": the ' belongs to the plain
// scalar m', the ']' closes the list). Found by fuzzing (tests/fuzz).
#include <string>

namespace crisp::presets {

// The 1-based line of the first ',' that starts a value outside [ ] and { }; 0 when none.
int blockCommaLine(const std::string& yaml_text);

// What the readers say about such a line (after "FILE:LINE: ").
inline constexpr const char* kBlockCommaMessage =
    "a ',' cannot start a value outside [ ] or { }; quote it (\",\") or remove it";

// The 1-based line of the first NUL byte; 0 when none. yaml-cpp takes text with NUL bytes in
// its first characters for UTF-16 or UTF-32 ("\0\0\0," is a ',' in UTF-32), which the check
// above, reading UTF-8, cannot follow; and YAML allows no NUL character in any encoding.
int nulByteLine(const std::string& yaml_text);
inline constexpr const char* kNulByteMessage =
    "a NUL byte; a YAML file here is UTF-8 text (save UTF-16 or UTF-32 files as UTF-8)";

// What every YAML reader refuses before yaml-cpp sees the text: line 0 when nothing.
struct YamlTextProblem {
  int line = 0;
  const char* message = "";
};
YamlTextProblem findYamlTextProblem(const std::string& yaml_text);

}  // namespace crisp::presets
