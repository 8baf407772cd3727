// The standard algorithm as a plug-in (the C ABI of estimator/plugin_abi.h): the harness loads
// it by path and calls create, update per readout, finish and destroy.

#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "estimator/plugin_abi.h"
#include "standard_algorithm.hpp"

namespace {

void say(char* error, size_t size, const char* what) { std::snprintf(error, size, "%s", what); }

}  // namespace

extern "C" {

int32_t tunnelsim_estimator_abi_version(void) { return TUNNELSIM_ESTIMATOR_ABI_VERSION; }

void* tunnelsim_estimator_create(const tunnelsim_option* options, int32_t count, char* error, size_t error_size) {
  try {
    std::map<std::string, std::string> given;
    for (int32_t i = 0; i < count; ++i) given[options[i].key] = options[i].value;
    return new example::Standard(example::StandardOptions::from(given));
  } catch (const std::exception& e) {
    say(error, error_size, e.what());
    return nullptr;
  }
}

int32_t tunnelsim_estimator_update(void* estimator, const tunnelsim_readout* r, tunnelsim_estimate* out, char*, size_t) {
  auto* standard = static_cast<example::Standard*>(estimator);
  out->distance_m = standard->update(r->pixel_flow_x_integral_rad, r->pixel_flow_y_integral_rad,
                                     r->gyro_x_rate_integral_rad, r->gyro_y_rate_integral_rad, r->range_raw_cm);
  out->fields = 1;
  return 0;
}

int32_t tunnelsim_estimator_finish(void*, char*, size_t) { return 0; }

void tunnelsim_estimator_destroy(void* estimator) { delete static_cast<example::Standard*>(estimator); }
}
