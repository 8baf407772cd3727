/* TunnelSim's estimator plug-in ABI, version 1 (docs/external_estimators.md).
 *
 * A plug-in is a shared library exporting the five functions below with C linkage. The harness
 * loads it by path (estimators.external.<name>.plugin), creates one estimator per run, hands it
 * every readout of the log in order, and destroys it. The readout is the same one the pipe
 * protocol sends and every built-in estimator reads. Plain C, so a plug-in may be written in C,
 * C++, Rust or anything else that can export C functions. */
#ifndef TUNNELSIM_ESTIMATOR_PLUGIN_ABI_H
#define TUNNELSIM_ESTIMATOR_PLUGIN_ABI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TUNNELSIM_ESTIMATOR_ABI_VERSION 1

/* One readout, the columns of a PX4Flow module's log.csv in SI units. */
typedef struct tunnelsim_readout {
  int64_t t_us;                        /* logger time of the read */
  uint32_t frame_count_since_last_readout;
  double pixel_flow_x_integral_rad;
  double pixel_flow_y_integral_rad;
  double gyro_x_rate_integral_rad;
  double gyro_y_rate_integral_rad;
  double gyro_z_rate_integral_rad;
  uint32_t integration_timespan_us;    /* time covered by valid frames only */
  uint32_t sonar_timestamp_us;
  double ground_distance_m;
  double gyro_temperature_degc;
  int32_t quality;                     /* 0..255 */
  int32_t range_raw_cm;                /* Lidar Lite raw reading, 0 = no return */
  int32_t imu_samples;                 /* accelerometer samples summed since the previous row */
  double imu_dv_x_mps;                 /* their velocity increment, camera frame, gravity included */
  double imu_dv_y_mps;
  double imu_dv_z_mps;
} tunnelsim_readout;

/* What the estimator answers to one readout. `fields` says how many of the three it set:
 * 1 the distance, 2 and the speed, 3 and the variance of the distance. */
typedef struct tunnelsim_estimate {
  double distance_m;                   /* distance travelled so far */
  double speed_mps;
  double variance_m2;
  int32_t fields;
} tunnelsim_estimate;

typedef struct tunnelsim_option {
  const char* key;
  const char* value;                   /* the text of its YAML scalar */
} tunnelsim_option;

/* Each returns 0 on success. On failure it writes a message of at most error_size bytes
 * (NUL included) into `error` and returns nonzero (create: returns NULL). */
int32_t tunnelsim_estimator_abi_version(void);
void* tunnelsim_estimator_create(const tunnelsim_option* options, int32_t option_count, char* error,
                                 size_t error_size);
int32_t tunnelsim_estimator_update(void* estimator, const tunnelsim_readout* readout,
                                   tunnelsim_estimate* estimate, char* error, size_t error_size);
/* After the last readout: a last chance to say the run went wrong. */
int32_t tunnelsim_estimator_finish(void* estimator, char* error, size_t error_size);
void tunnelsim_estimator_destroy(void* estimator);

#ifdef __cplusplus
}
#endif

#endif /* TUNNELSIM_ESTIMATOR_PLUGIN_ABI_H */
