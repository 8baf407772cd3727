#pragma once
// The flight replay's only contact with the outside: read a whole file, append to another,
// stop with a code. On a Cortex-M under QEMU this is ARM semihosting (io_semihosting.cpp);
// on the host, stdio (io_host.cpp). The estimators themselves do no I/O.

#include <cstddef>

namespace tunnelsim::flight {

/// Reads the file into `buffer` (at most `capacity` bytes); returns the bytes read, or -1.
long readFile(const char* path, char* buffer, size_t capacity);
/// Opens `path` for writing (truncated); false if it cannot.
bool openOutput(const char* path);
/// Appends to the file openOutput opened.
void write(const char* text, size_t length);
/// Closes the output and ends the program with `code`.
[[noreturn]] void finish(int code);

}  // namespace tunnelsim::flight
