#include <cstdio>
#include <cstdlib>

#include "io.hpp"

namespace tunnelsim::flight {
namespace {
std::FILE* output = nullptr;
}

long readFile(const char* path, char* buffer, size_t capacity) {
  std::FILE* in = std::fopen(path, "rb");
  if (!in) return -1;
  const size_t n = std::fread(buffer, 1, capacity, in);
  std::fclose(in);
  return static_cast<long>(n);
}

bool openOutput(const char* path) { return (output = std::fopen(path, "wb")) != nullptr; }

void write(const char* text, size_t length) { std::fwrite(text, 1, length, output); }

void finish(int code) {
  if (output) std::fclose(output);
  std::exit(code);
}

}  // namespace tunnelsim::flight
