#pragma once
// Shared by the fuzz targets: the robot models they load once, a FuzzedDataProvider-like
// reader for the binary input formats, and the check that stops a run on a broken invariant.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "crisp/model/model.hpp"
#include "crisp/model/urdf_loader.hpp"

namespace crisp::fuzz {

// A broken invariant is a finding: report it and abort, so libFuzzer keeps the input.
#define CRISP_FUZZ_CHECK(condition)                                                           \
  do {                                                                                        \
    if (!(condition)) {                                                                       \
      std::fprintf(stderr, "%s:%d: fuzz check failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                           \
    }                                                                                         \
  } while (0)

// The FR3 of datasets/robots (base to the hand's TCP), loaded once per process.
inline const Model& fr3Model() {
  static const Model model =
      loadUrdfModel(std::string(CRISP_DATA_DIR) + "/robots/fr3/fr3.urdf", "base", "fr3_hand_tcp");
  return model;
}

// Takes values off the front of the input; past its end everything reads as zero.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::size_t remaining() const { return size_ - offset_; }

  std::uint8_t byte() { return offset_ < size_ ? data_[offset_++] : 0; }

  template <typename T>
  T integral() {
    T value{};
    unsigned char bytes[sizeof(T)] = {};
    for (std::size_t i = 0; i < sizeof(T); ++i) bytes[i] = byte();
    std::memcpy(&value, bytes, sizeof(T));
    return value;
  }

  // Any bit pattern: NaN, Inf, subnormals included.
  double number() { return integral<double>(); }

  // A length byte, then that many bytes (fewer at the end of the input).
  std::string text(std::size_t max_length = 64) {
    std::size_t length = byte();
    if (length > max_length) length %= max_length + 1;
    std::string out;
    while (out.size() < length && offset_ < size_) out.push_back(static_cast<char>(byte()));
    return out;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t offset_ = 0;
};

}  // namespace crisp::fuzz
