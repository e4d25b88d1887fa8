# The plexus_std plugin: the standard signal, control and plant blocks (README.md lists them).
#
# Component sources are compiled once, into plexus_std_components, which both the plugin and the
# unit tests link. The PID law and its gain schedule are a library of their own so that other
# controllers (2-DOF, ...) reuse them: target_link_libraries(<target> PRIVATE plexus_std_pid_law)
# and #include "std/pid/pid_law.h" / "std/pid/gain_schedule.h". So are the fractional-order PI
# law, its discretisations and its loop analysis (plexus_std_fractional_pi), for the
# plexus_loop_check tool and the benchmarks.

# Sources include each other as "std/<component>/<file>.h", from the plugins/ directory.
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH PLEXUS_STD_INCLUDE_DIR)

add_library(plexus_std_pid_law STATIC pid/pid_law.cpp pid/gain_schedule.cpp)
# Algorithm 1 of the PneuNet study, for tuners of any controller.
add_library(plexus_std_tuning STATIC tuning/coordinate_descent.cpp)
add_library(plexus_std_fractional_pi STATIC
  fractional_pi/fractional_pi_law.cpp
  fractional_pi/grunwald_letnikov.cpp
  fractional_pi/loop_analysis.cpp
  fractional_pi/oustaloup.cpp)
target_link_libraries(plexus_std_fractional_pi PUBLIC plexus_std_pid_law)
foreach(library plexus_std_pid_law plexus_std_tuning plexus_std_fractional_pi)
  target_include_directories(${library} PUBLIC
    "${PLEXUS_STD_INCLUDE_DIR}"
    "$<TARGET_PROPERTY:plexus,INTERFACE_INCLUDE_DIRECTORIES>")
endforeach()

add_library(plexus_std_components STATIC
  csv_recorder/csv_recorder.cpp
  delay/delay.cpp
  first_order_plant/first_order_plant.cpp
  fractional_pi/fractional_pi.cpp
  gain/gain.cpp
  pid/pid.cpp
  rls_identification/recursive_least_squares.cpp
  rls_identification/rls_first_order.cpp
  signal_source/signal_source.cpp
  tuning/coordinate_descent_tuner.cpp
  watchdog/watchdog.cpp)
# Only the SDK's headers: the symbols come from libplexus, linked by the plugin and the tests.
target_include_directories(plexus_std_components PUBLIC
  "${PLEXUS_STD_INCLUDE_DIR}"
  "$<TARGET_PROPERTY:plexus,INTERFACE_INCLUDE_DIRECTORIES>")
# The recorder turns samples into text through SampleText, which libplexus_reflect implements.
target_link_libraries(plexus_std_components
  PUBLIC plexus_std_pid_law plexus_std_fractional_pi plexus_std_tuning fastcdr plexus_reflect)
add_dependencies(plexus_std_components plexus_msgs)

# Both end up in a shared object that exports nothing but the plugin descriptor.
set_target_properties(plexus_std_pid_law plexus_std_tuning plexus_std_fractional_pi
  plexus_std_components PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

plexus_add_plugin(plexus_std
  SOURCES plugin.cpp
  LIBRARIES plexus_std_components
  INSTALL)

if(PLEXUS_BUILD_TESTS)
  # plexus_std_test(<name> SOURCES ...): plexus_component_test() against the std components.
  function(plexus_std_test name)
    plexus_component_test(${name} ${ARGN} LIBRARIES plexus_std_components)
  endfunction()

  plexus_std_test(plexus_std_common_test
    SOURCES common/one_step_hold_test.cpp common/piecewise_linear_test.cpp common/random_test.cpp)
  # OneStepHold's test binds an input to a topic it writes itself (PortAccess, a base internal):
  # a sample at a step's own time before the step, which the harness cannot write.
  target_link_libraries(plexus_std_common_test PRIVATE plexus_base_internal)
  plexus_std_test(plexus_std_signal_source_test SOURCES signal_source/signal_source_test.cpp)
  plexus_std_test(plexus_std_gain_test SOURCES gain/gain_test.cpp)
  plexus_std_test(plexus_std_watchdog_test SOURCES watchdog/watchdog_test.cpp)
  plexus_std_test(plexus_std_first_order_plant_test
    SOURCES first_order_plant/first_order_plant_test.cpp)
  plexus_std_test(plexus_std_pid_test
    SOURCES pid/pid_law_test.cpp pid/gain_schedule_test.cpp pid/pid_test.cpp)
  plexus_std_test(plexus_std_fractional_pi_test
    SOURCES fractional_pi/grunwald_letnikov_test.cpp fractional_pi/oustaloup_test.cpp
            fractional_pi/fractional_pi_law_test.cpp fractional_pi/loop_analysis_test.cpp
            fractional_pi/fractional_pi_test.cpp)
  plexus_std_test(plexus_std_rls_identification_test
    SOURCES rls_identification/recursive_least_squares_test.cpp
            rls_identification/rls_first_order_test.cpp)
  plexus_std_test(plexus_std_delay_test SOURCES delay/delay_test.cpp)
  plexus_std_test(plexus_std_tuning_test
    SOURCES tuning/coordinate_descent_test.cpp tuning/coordinate_descent_tuner_test.cpp)
  plexus_std_test(plexus_std_csv_recorder_test SOURCES csv_recorder/csv_recorder_test.cpp)
endif()
