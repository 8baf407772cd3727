// ARM semihosting (the debugger's own I/O, which QEMU serves with -semihosting): each call
// is an operation number in r0, a pointer to its arguments in r1, and `bkpt 0xab` on M-profile.
#include <cstdint>

#include "io.hpp"

namespace tunnelsim::flight {
namespace {

enum Operation : uint32_t {
  kOpen = 0x01, kClose = 0x02, kWrite = 0x05, kRead = 0x06, kFileLength = 0x0C, kExitExtended = 0x20
};
constexpr uint32_t kModeRead = 1, kModeWrite = 5;      // ISO C modes "rb" and "wb"
constexpr uint32_t kApplicationExit = 0x20026;         // ADP_Stopped_ApplicationExit

uint32_t call(uint32_t operation, const void* arguments) {
  register uint32_t r0 asm("r0") = operation;
  register const void* r1 asm("r1") = arguments;
  asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

uint32_t length(const char* text) {
  uint32_t n = 0;
  while (text[n]) ++n;
  return n;
}

int32_t output = -1;

}  // namespace

long readFile(const char* path, char* buffer, size_t capacity) {
  const uint32_t open[3] = {reinterpret_cast<uint32_t>(path), kModeRead, length(path)};
  const int32_t fd = static_cast<int32_t>(call(kOpen, open));
  if (fd < 0) return -1;
  const uint32_t size_args[1] = {static_cast<uint32_t>(fd)};
  const int32_t size = static_cast<int32_t>(call(kFileLength, size_args));
  const uint32_t want = size < 0 || static_cast<size_t>(size) > capacity ? capacity : static_cast<uint32_t>(size);
  const uint32_t read[3] = {static_cast<uint32_t>(fd), reinterpret_cast<uint32_t>(buffer), want};
  const uint32_t left = call(kRead, read);  // the bytes it did not read
  call(kClose, size_args);
  return static_cast<long>(want - left);
}

bool openOutput(const char* path) {
  const uint32_t open[3] = {reinterpret_cast<uint32_t>(path), kModeWrite, length(path)};
  output = static_cast<int32_t>(call(kOpen, open));
  return output >= 0;
}

void write(const char* text, size_t n) {
  const uint32_t args[3] = {static_cast<uint32_t>(output), reinterpret_cast<uint32_t>(text), static_cast<uint32_t>(n)};
  call(kWrite, args);
}

void finish(int code) {
  if (output >= 0) {
    const uint32_t args[1] = {static_cast<uint32_t>(output)};
    call(kClose, args);
  }
  const uint32_t args[2] = {kApplicationExit, static_cast<uint32_t>(code)};
  call(kExitExtended, args);
  for (;;) {
  }
}

}  // namespace tunnelsim::flight
