// Checks presets::blockCommaLine against yaml-cpp itself on every text up to a length over
// a small alphabet of YAML's indicators: a text yaml-cpp 0.7 hangs on (it allocates until
// memory runs out) must be refused by the check ("missed" otherwise), and a text yaml-cpp
// loads should not be ("refused" counts those, when asked with --all).
//
//   yaml_check_enumeration MAX_LENGTH [ALPHABET] [--all]
//
// ALPHABET defaults to the characters that open, close or separate YAML tokens, with 'a'
// for any plain text. Each text is loaded in a child process with 256 MB of address space
// and a 1 s alarm; a child that runs out of memory or time counts as a hang. Without --all
// only texts the check lets through are loaded (the ones that could be missed), which is
// much faster. Exit status 1 if any hang was missed. Not a ctest test: length 5 takes
// minutes, and a sanitizer's runtime cannot run under the address-space limit.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "crisp/presets/yaml_text_check.hpp"

namespace {

enum class Outcome { kLoaded, kError, kHang };

Outcome loadInChild(const std::string& text) {
  const pid_t child = fork();
  if (child == 0) {
    alarm(1);
    const rlim_t limit = rlim_t{256} << 20;
    const rlimit address_space{limit, limit};
    setrlimit(RLIMIT_AS, &address_space);
    try {
      YAML::LoadAll(text);
      _exit(0);
    } catch (const std::bad_alloc&) {
      _exit(2);
    } catch (...) {
      _exit(1);
    }
  }
  int status = 0;
  waitpid(child, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) == 2) return Outcome::kHang;
  return WEXITSTATUS(status) == 0 ? Outcome::kLoaded : Outcome::kError;
}

std::string printable(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '\n' ? std::string("\\n") : std::string(1, c);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::atoi(argv[1]) <= 0) {
    std::fprintf(stderr, "usage: %s MAX_LENGTH [ALPHABET] [--all]\n", argv[0]);
    return 2;
  }
  const int max_length = std::atoi(argv[1]);
  std::string alphabet = "[]{},'\"a: !&#\n-";
  bool all = false;
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--all") {
      all = true;
    } else {
      alphabet = argv[i];
    }
  }
  const std::size_t base = alphabet.size();
  long loaded = 0, hangs = 0, missed = 0, refused = 0;
  for (int length = 1; length <= max_length; ++length) {
    long count = 1;
    for (int j = 0; j < length; ++j) count *= static_cast<long>(base);
    for (long code = 0; code < count; ++code) {
      std::string text;
      for (long rest = code, j = 0; j < length; ++j, rest /= static_cast<long>(base))
        text += alphabet[static_cast<std::size_t>(rest) % base];
      const bool refused_by_check = crisp::presets::blockCommaLine(text) > 0;
      if (refused_by_check && !all) continue;
      ++loaded;
      const Outcome outcome = loadInChild(text);
      if (outcome == Outcome::kHang) ++hangs;
      if (outcome == Outcome::kHang && !refused_by_check) {
        if (++missed <= 20) std::printf("missed:  \"%s\"\n", printable(text).c_str());
      }
      if (outcome == Outcome::kLoaded && refused_by_check) {
        if (++refused <= 20)
          std::printf("refused: \"%s\" (yaml-cpp loads it)\n", printable(text).c_str());
      }
    }
    std::printf("length %d: %ld texts loaded, %ld hangs, %ld missed, %ld refused\n", length, loaded,
                hangs, missed, refused);
    std::fflush(stdout);
  }
  return missed > 0 ? 1 : 0;
}
