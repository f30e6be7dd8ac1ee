// The regression driver of the fuzz targets for builds without libFuzzer: runs a target's
// LLVMFuzzerTestOneInput once on every file given, or on every file of every directory given
// (sorted by name, hidden files and README* skipped). A missing directory is skipped with a
// note, so a target without regressions yet needs no placeholder. Any crash, sanitizer report
// or escaped exception fails the process, and with it the test.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

namespace fs = std::filesystem;

namespace {

bool skipped(const fs::path& path) {
  const std::string name = path.filename().string();
  return name.empty() || name[0] == '.' || name.rfind("README", 0) == 0;
}

int runFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "replay: cannot read %s\n", path.c_str());
    return 1;
  }
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  std::fprintf(stderr, "replay: %s (%zu bytes)\n", path.c_str(), bytes.size());
  // A copy in a buffer of exactly its size, so that ASan sees any read past the end.
  std::vector<std::uint8_t> input(bytes.begin(), bytes.end());
  LLVMFuzzerTestOneInput(input.empty() ? nullptr : input.data(), input.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize != nullptr) LLVMFuzzerInitialize(&argc, &argv);
  int failures = 0;
  std::size_t files = 0;
  for (int i = 1; i < argc; ++i) {
    const fs::path path = argv[i];
    std::error_code error;
    if (fs::is_directory(path, error)) {
      std::vector<fs::path> entries;
      for (const auto& entry : fs::directory_iterator(path))
        if (entry.is_regular_file() && !skipped(entry.path())) entries.push_back(entry.path());
      std::sort(entries.begin(), entries.end());
      for (const fs::path& entry : entries) {
        failures += runFile(entry);
        ++files;
      }
    } else if (fs::exists(path, error)) {
      failures += runFile(path);
      ++files;
    } else {
      std::fprintf(stderr, "replay: %s does not exist (skipped)\n", path.c_str());
    }
  }
  std::fprintf(stderr, "replay: %zu inputs, %d unreadable\n", files, failures);
  return failures == 0 ? 0 : 1;
}
