# Seeded synthetic tracking data with known truth, for tests and benches.
add_library(ciscal_sim
  distortion.cc
  random.cc
  smooth_error_field.cc
  synthetic.cc
  synthetic_pa2.cc
  synthetic_realistic.cc
)
add_library(ciscal::sim ALIAS ciscal_sim)
set_target_properties(ciscal_sim PROPERTIES EXPORT_NAME sim)
target_link_libraries(ciscal_sim
  PUBLIC ciscal_core
  PRIVATE glog::glog $<BUILD_INTERFACE:ciscal_warnings>)

# Point registration: landmark problems with known truth.
target_sources(ciscal_sim PRIVATE synthetic_landmarks.cc)

# Multi-pivot recordings: landmark-digitizing sessions.
target_sources(ciscal_sim PRIVATE synthetic_multi_pivot.cc)

# Spin calibration: a tool twisted about its shaft.
target_sources(ciscal_sim PRIVATE synthetic_spin.cc)
