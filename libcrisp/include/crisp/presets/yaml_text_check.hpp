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

}  // namespace crisp::presets
