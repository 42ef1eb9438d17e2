spsim_add_test(test_impact_unit
  SOURCES kernels_test.cpp solver_test.cpp config_test.cpp surface_tension_ramp_test.cpp
  LIBS spsim_impact
  LABELS unit)
spsim_add_test(test_impact_validation
  SOURCES validation_test.cpp
  LIBS spsim_impact
  LABELS validation TIMEOUT 900)
# the static drop's full grid (3 radii x 16/20/24 per diameter, 20 capillary times a run) takes
# about an hour of CPU
spsim_add_test(test_impact_slow
  SOURCES slow_test.cpp
  LIBS spsim_impact
  LABELS slow TIMEOUT 7200)
# Developer tool: run a scene, a dam-break resolution or a benchmark without the CLI.
add_executable(impact_dev dev_main.cpp)
target_link_libraries(impact_dev PRIVATE spsim_impact)
include(${CMAKE_CURRENT_SOURCE_DIR}/heat.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/splat.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/library.cmake)
spsim_add_test(test_impact_surface
  SOURCES surface_test.cpp
  LIBS spsim_impact
  LABELS unit)
spsim_add_test(test_impact_stress
  SOURCES stress_test.cpp
  LIBS spsim_impact
  LABELS slow TIMEOUT 3600)
# Developer tool: single runs of the capillary validation cases (static drop, contact angle).
add_executable(impact_capillary_dev capillary_dev_main.cpp)
target_link_libraries(impact_capillary_dev PRIVATE spsim_impact)
