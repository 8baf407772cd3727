#pragma once
// When the module's Teensy reads the PX4Flow, and which of its reads the bus loses.

#include <cstdint>
#include <random>

#include "sim/module/faults.hpp"

namespace tunnelsim::sim {

class ReadSchedule {
 public:
  /// `clock_ppm`: how much faster the Teensy's crystal runs than the PX4Flow's, so its reads
  /// slide slowly through the phase of the sensor's frames.
  ReadSchedule(double rate_hz, double clock_ppm, I2cFaults faults, uint64_t seed);
  struct Read {
    int64_t t_us;  ///< when the transfer starts
    bool missed;   ///< NACKed: nothing reaches the sensor or the log
  };
  /// The next read; without faults exactly one period after the previous.
  const Read& next() const { return next_; }
  /// Moves on to the read after next().
  void advance();

 private:
  Read draw();
  double period_us_;
  double t_us_ = 0;  ///< the last read's start, unrounded
  I2cFaults faults_;
  std::mt19937_64 rng_;
  Read next_;
};

/// How long a read of `bytes` bytes holds the bus: start, address + W, register, repeated
/// start, address + R, then the data, 9 clocks (8 bits and the acknowledge) each.
int64_t transferDuration_us(int bytes, double clock_hz);

}  // namespace tunnelsim::sim
