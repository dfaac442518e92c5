#pragma once
// Shared helpers of the libFuzzer targets (tests/fuzz/fuzz_*.cpp): input splitting, a byte
// reader, and a check that aborts, so a broken invariant is a crash libFuzzer records.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

namespace gaitcast::fuzz {

/// Aborts with a message: libFuzzer saves the input as a crash, the replay test fails.
[[noreturn]] inline void fail(const char* file, int line, const std::string& what) {
  std::fprintf(stderr, "%s:%d: fuzz check failed: %s\n", file, line, what.c_str());
  std::abort();
}
#define GAITCAST_FUZZ_CHECK(cond, what)                                     \
  do {                                                                      \
    if (!(cond)) ::gaitcast::fuzz::fail(__FILE__, __LINE__, #cond ": " + std::string(what)); \
  } while (0)

/// With GAITCAST_FUZZ_VERBOSE=1 in the environment, says what became of an input (accepted,
/// or which refusal): for checking that seeds reach what they were written for.
inline void note(const std::string& what) {
  static const bool verbose = std::getenv("GAITCAST_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "  -> %s\n", what.c_str());
}

/// A two-file input: the part before the first separator line "%%" and the part after it
/// (empty when there is none). Corpus files stay readable: angles, "%%", events.
struct TwoParts {
  std::string_view first, second;
};
inline TwoParts split_two(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kSep = "\n%%\n";
  const std::size_t at = all.find(kSep);
  if (at == std::string_view::npos) return {all, {}};
  return {all.substr(0, at + 1), all.substr(at + kSep.size())};
}

/// Lines as an editor counts them (a last line without '\n' counts).
inline std::size_t count_lines(std::string_view text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n + 1;
}

/// Reads fixed-size values from the fuzzer's bytes; zeros once they run out.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  std::size_t remaining() const { return empty() ? 0 : size_ - pos_; }
  std::uint8_t u8() { return empty() ? 0 : data_[pos_++]; }
  std::int8_t i8() { return static_cast<std::int8_t>(u8()); }
  std::int16_t i16() { return static_cast<std::int16_t>(static_cast<std::uint16_t>(u8() | (u8() << 8))); }
  /// Raw IEEE bits: NaN, Inf, denormals and huge values all reachable.
  double raw_double() {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(u8()) << (8 * i);
    double d = 0.0;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  /// One of the values that break arithmetic, chosen by a byte.
  double special() {
    static constexpr double kValues[] = {
        __builtin_nan(""), __builtin_inf(), -__builtin_inf(), 1.7976931348623157e308, -1.7976931348623157e308,
        2.2250738585072014e-308, 4.9406564584124654e-324, 0.0, -0.0, 1e6, -1e6, 1e-300, 1e150, 3.0, -3.0};
    return kValues[u8() % (sizeof kValues / sizeof kValues[0])];
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace gaitcast::fuzz
