// Helpers of the libFuzzer targets: the input as text, or as a file for readers that take a path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace vs::fuzz {

/// The fuzzer's bytes as a string.
inline std::string text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// A file holding the fuzzer's bytes, deleted when it goes out of scope (one path per process, rewritten per input).
class InputFile {
public:
  InputFile(const uint8_t* data, size_t size, const char* suffix) {
    const char* tmp = std::getenv("TMPDIR");
    path_ = std::string(tmp && *tmp ? tmp : "/tmp") + "/vs-fuzz-" + std::to_string(getpid()) + suffix;
    if (std::FILE* f = std::fopen(path_.c_str(), "wb")) {
      if (size > 0) std::fwrite(data, 1, size, f);
      std::fclose(f);
    }
  }
  ~InputFile() { std::remove(path_.c_str()); }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  /// The file's path.
  const std::string& path() const { return path_; }

private:
  std::string path_;
};

} // namespace vs::fuzz
