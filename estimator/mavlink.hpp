#pragma once
// Readouts as MAVLink 2 messages, framed from the protocol's specification: OPTICAL_FLOW_RAD
// (106) as a PX4Flow sends it, and DISTANCE_SENSOR (132) for the lidar, each with its CRC_EXTRA,
// the payload's trailing zeros cut as MAVLink 2 does. Unsigned; no incompatible flags.

#include <cstdint>
#include <string>

#include "estimator/measurement.hpp"
#include "estimator/readout.hpp"

namespace tunnelsim::estimator {

/// Who sends: the system and component ids every frame carries.
struct MavlinkSender {
  uint8_t system_id = 1;
  uint8_t component_id = 158;  ///< MAV_COMP_ID_PERIPHERAL
};

/// Frames one message; `sequence` is the sender's counter (it wraps at 256).
std::string mavlinkFrame(uint32_t message_id, uint8_t crc_extra, std::string payload, uint8_t sequence, const MavlinkSender& from);

/// OPTICAL_FLOW_RAD of a readout: its integrals, timespan, quality, gyro temperature (cdegC);
/// `range_m` as its distance (negative: unknown).
std::string opticalFlowRad(const Readout& r, double range_m, uint8_t sequence, const MavlinkSender& from);

/// DISTANCE_SENSOR of the Lidar Lite v3 (5 cm to 40 m, laser, facing down): `range_m` in
/// centimetres, or signal_quality 1 (invalid) and current_distance 0 when there is none.
std::string distanceSensor(const Readout& r, double range_m, uint8_t sequence, const MavlinkSender& from);

/// The X.25 checksum MAVLink uses (CRC-16/MCRF4XX), over `bytes` from `crc`.
uint16_t mavlinkCrc(const std::string& bytes, uint16_t crc = 0xFFFF);

}  // namespace tunnelsim::estimator
