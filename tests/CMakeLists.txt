# plexus_test(<name> SOURCES ... [LIBRARIES ...]): one GoogleTest executable, its tests registered
# with ctest one by one. Tests run with their own temporary directory as working directory.
function(plexus_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gmock GTest::gtest_main)
  # A test sees the layers it links (core/CMakeLists.txt), like the code it tests.
  target_include_directories(${name} PRIVATE "${CMAKE_SOURCE_DIR}/tests")
  target_compile_definitions(${name} PRIVATE
    PLEXUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    PLEXUS_BINARY_DIR="${CMAKE_BINARY_DIR}"
    PLEXUS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
endfunction()

# The network-namespace LAN that the tests across machines run on (tests/support/netns.h).
plexus_test(netns_test SOURCES support/netns_test.cpp support/netns.cpp support/process.cpp)

add_subdirectory(core)
add_subdirectory(cli)
add_subdirectory(fuzz)
add_subdirectory(interop)
add_subdirectory(layering)
add_subdirectory(pneunet_campaign)
add_subdirectory(neck_campaign)
add_subdirectory(hand_campaign)
add_subdirectory(sdk)
add_subdirectory(testrun)
add_subdirectory(tools)

# Every *.test.xml under tests/ and configs/ is a ctest test of its own, run by `plexus test`
# (docs/testing.md): adding a file adds a test.
file(GLOB_RECURSE PLEXUS_TEST_FILES CONFIGURE_DEPENDS
  "${CMAKE_SOURCE_DIR}/tests/*.test.xml" "${CMAKE_SOURCE_DIR}/configs/*.test.xml")
foreach(test_file IN LISTS PLEXUS_TEST_FILES)
  file(RELATIVE_PATH name "${CMAKE_SOURCE_DIR}" "${test_file}")
  add_test(NAME "stack/${name}" COMMAND plexus_cli test "${test_file}")
  set_tests_properties("stack/${name}" PROPERTIES TIMEOUT 120)
endforeach()

# The same files with a plausible mistake set on the command line: each must fail (an assertion
# failed, not an error), so that the file's bounds stay tight enough to tell the mistake from the
# graph (the files' comments derive the bounds). Named stack-must-fail/<file>/<what>.
function(plexus_stack_must_fail file what)
  add_test(NAME "stack-must-fail/${file}/${what}"
           COMMAND plexus_cli test "${CMAKE_SOURCE_DIR}/${file}" ${ARGN})
  set_tests_properties("stack-must-fail/${file}/${what}" PROPERTIES
    TIMEOUT 120 PASS_REGULAR_EXPRESSION "assertions, [0-9]+ passed, [1-9][0-9]* failed")
endfunction()
set(closed_loop configs/examples/closed_loop.test.xml)
plexus_stack_must_fail(${closed_loop} no_anti_windup --set controller.anti_windup=none)
plexus_stack_must_fail(${closed_loop} back_calculation --set controller.anti_windup=back_calculation)
plexus_stack_must_fail(${closed_loop} twice_kp --set controller.kp=8)
plexus_stack_must_fail(${closed_loop} kp_plus_10_percent --set controller.kp=4.4)
plexus_stack_must_fail(${closed_loop} twice_ki --set controller.ki=16)
set(fractional_pi configs/examples/fractional_pi.test.xml)
plexus_stack_must_fail(${fractional_pi} ki_plus_10_percent --set controller.ki=1.64)
plexus_stack_must_fail(${fractional_pi} integer_order --set controller.lambda=1)
plexus_stack_must_fail(${fractional_pi} short_memory --set controller.memory=10)
plexus_stack_must_fail(${closed_loop} slower_plant --set plant.time_constant=0.55)
set(tracking configs/pneunet/tracking_comparison.test.xml)
plexus_stack_must_fail(${tracking} piecewise_as_fuzzy --set controller_piecewise_slow.schedule=fuzzy)
plexus_stack_must_fail(${tracking} fuzzy_as_piecewise --set controller_fuzzy_slow.schedule=piecewise)
foreach(stack pid_slow pid_fast)
  plexus_stack_must_fail(${tracking} twice_kp_${stack} --set controller_${stack}.kp=2)
endforeach()
foreach(stack piecewise_slow piecewise_fast fuzzy_slow fuzzy_fast)
  plexus_stack_must_fail(${tracking} twice_kp_${stack} --set controller_${stack}.kp_schedule=2,2,2)
endforeach()
set(step tests/testrun/fixtures/closed_loop_step.test.xml)
plexus_stack_must_fail(${step} twice_kp --set controller.kp=8)
set(hinge configs/orientation/hinge_joint.test.xml)
plexus_stack_must_fail(${hinge} axis_up_not_the_hinge --set joint.axis=0,0,1)
set(broad_02 configs/orientation/broad_estimators_02.test.xml)
plexus_stack_must_fail(${broad_02} madgwick_beta_10x --set madgwick.beta=1.2)
plexus_stack_must_fail(${broad_02} mahony_kp_10x --set mahony.kp=7.4)
plexus_stack_must_fail(${broad_02} mekf_acc_noise_10x --set mekf.acc_noise_m_s2=5)
plexus_stack_must_fail(${broad_02} mekf_gyr_noise_tenth --set mekf.gyr_noise_rad_s=0.005,0.005,0.005)
plexus_stack_must_fail(${broad_02} bias_aware_acc_tau_tenth --set bias_aware.acc_tau_s=0.3)
set(broad_07 configs/orientation/broad_estimators_07.test.xml)
plexus_stack_must_fail(${broad_07} madgwick_beta_10x --set madgwick.beta=1.2)
plexus_stack_must_fail(${broad_07} mahony_kp_10x --set mahony.kp=7.4)
plexus_stack_must_fail(${broad_07} mekf_6d --set mekf.use_magnetometer=false)
set(canopen_sim configs/canopen/three_drives_sim.test.xml)
plexus_stack_must_fail(${canopen_sim} default_encoder_lines --set drive1.encoder_lines=2000)
plexus_stack_must_fail(${canopen_sim} no_gear_ratio --set drive3.gear_ratio=1)
plexus_stack_must_fail(${canopen_sim} softer_position_loop --set sim2.position_gain=15)
plexus_stack_must_fail(configs/canopen/heartbeat_loss.test.xml consumer_400_ms
  --set drive2.heartbeat_consumer_ms=400)
plexus_stack_must_fail(configs/canopen/sdo_retry.test.xml one_retry --set drive1.sdo_retries=1)
plexus_stack_must_fail(configs/canopen/bus_off.test.xml no_restart --set master.restart_after_ms=0)
plexus_stack_must_fail(configs/canopen/emcy_during_motion.test.xml quick_stop_disables
  --set drive3.quick_stop_option=disable_drive)
plexus_stack_must_fail(configs/canopen/interlock.test.xml drive1_coasts
  --set drive1.quick_stop_option=disable_drive)
plexus_stack_must_fail(configs/neck/open_loop.test.xml no_payload --set plant.payload=0)
plexus_stack_must_fail(configs/neck/open_loop.test.xml motor_ki_7 --set motor_loop1.ki=7)
plexus_stack_must_fail(configs/neck/closed_loop.test.xml proportional_only
  --set inclination_loop.ki=0)
plexus_stack_must_fail(configs/neck/imu_silent.test.xml slow_interlock --set interlock.timeout=0.5)
plexus_stack_must_fail(configs/neck/identification.test.xml no_payload --set plant.payload=0)
plexus_stack_must_fail(configs/hand/simulated_hand.test.xml one_bar
  --set middle_upper_setpoint.amplitude=100000)
set(hand_zeros 0,0,0,0,0,0,0,0,0,0,0,0)
plexus_stack_must_fail(configs/hand/tracking_step.test.xml no_derivative
  --set controller.kd=${hand_zeros})
plexus_stack_must_fail(configs/hand/tracking_small_steps.test.xml upright_without_integral
  --set hand.placement=upright --set controller.ki=${hand_zeros})
plexus_stack_must_fail(configs/hand/tracking_sine.test.xml half_hertz
  --set ring_lower_reference.frequency=0.5)
plexus_stack_must_fail(configs/hand/tracking_sine_1hz.test.xml fifteen_degrees
  --set ring_lower_reference.amplitude=0.26)
plexus_stack_must_fail(configs/hand/tracking_blocked.test.xml no_anti_windup
  --set controller.anti_windup=none)
plexus_stack_must_fail(configs/hand/tracking_blocked_windup.test.xml with_anti_windup
  --set controller.anti_windup=clamping)
plexus_stack_must_fail(configs/hand/closed_loop_hold.test.xml no_zero_angles
  --set joint_angles.zero_angles_rad=${hand_zeros})
plexus_stack_must_fail(configs/hand/closed_loop_step_sine.test.xml half_hertz
  --set index_lower_reference.frequency=0.5 --set middle_upper_reference.frequency=0.5)
plexus_stack_must_fail(configs/hand/closed_loop_silent_hub.test.xml slow_interlock
  --set interlock.timeout=0.5)
plexus_stack_must_fail(configs/hand/closed_loop_silent_phalanx.test.xml slow_interlock
  --set interlock.timeout=0.5)
plexus_stack_must_fail(configs/hand/estimation_stuck.test.xml paper_checks_only
  --set ring_mekf.stuck_samples=100000)
set(hand_bno configs/hand/simulated_bno.test.xml)
plexus_stack_must_fail(${hand_bno} palm_uncalibrated --set bno_palm.calibration=none)
plexus_stack_must_fail(${hand_bno} thumb_started_during_release
  --set bno_thumb_lower.start_delay=0)
plexus_stack_must_fail(${hand_bno} unknown_gyro_bias --set hand.gyro_bias=0.02)
set(canopen_pp configs/canopen/profile_position.test.xml)
plexus_stack_must_fail(${canopen_pp} slower_profile --set drive1.profile_velocity=18)
plexus_stack_must_fail(${canopen_pp} half_acceleration --set drive1.profile_acceleration=20)
plexus_stack_must_fail(${canopen_pp} default_encoder_lines --set drive1.encoder_lines=2000)
set(canopen_pv configs/canopen/profile_velocity.test.xml)
plexus_stack_must_fail(${canopen_pv} half_acceleration --set drive1.profile_acceleration=20)
plexus_stack_must_fail(${canopen_pv} slow_loop_2_ms --set drive1.slow_loop_ms=2)
# The CANopen graphs without a test file of their own must pass the graph check: the UDP graph
# (run by tests/cli/canopen_udp_test.cpp) and the hardware graph (no hardware here).
foreach(graph three_drives_udp neck_hardware)
  add_test(NAME "check/configs/canopen/${graph}.xml"
           COMMAND plexus_cli check "${CMAKE_SOURCE_DIR}/configs/canopen/${graph}.xml")
  set_tests_properties("check/configs/canopen/${graph}.xml" PROPERTIES TIMEOUT 60)
endforeach()
# Likewise the neck's: the hardware graph (socketcan:can0, the Arduino), and the two processes of
# the UDP closed loop (run by tests/cli/neck_udp_test.cpp).
foreach(graph hardware plant_udp closed_loop_udp)
  add_test(NAME "check/configs/neck/${graph}.xml"
           COMMAND plexus_cli check "${CMAKE_SOURCE_DIR}/configs/neck/${graph}.xml")
  set_tests_properties("check/configs/neck/${graph}.xml" PROPERTIES TIMEOUT 60)
endforeach()
# The hand's: the hardware graph (the hub's serial port, the valve terminal's address), the
# replay graph and the run it replays; and the replay itself, over DDS domain 196.
foreach(graph hardware replay recording)
  add_test(NAME "check/configs/hand/${graph}.xml"
           COMMAND plexus_cli check "${CMAKE_SOURCE_DIR}/configs/hand/${graph}.xml")
  set_tests_properties("check/configs/hand/${graph}.xml" PROPERTIES TIMEOUT 60)
endforeach()
# The hub-to-valve latency benchmark's graph (bench/hand_latency.sh): hardware.xml with its
# settings, so that a change of hardware.xml's names shows here rather than in a benchmark run.
add_test(NAME "check/bench/configs/hand_latency.xml"
         COMMAND plexus_cli check "${CMAKE_SOURCE_DIR}/bench/configs/hand_latency.xml")
set_tests_properties("check/bench/configs/hand_latency.xml" PROPERTIES TIMEOUT 60)
add_test(NAME "replay/configs/hand/replay.xml"
         COMMAND sh "${CMAKE_SOURCE_DIR}/configs/hand/replay_test.sh" $<TARGET_FILE:plexus_cli>
                 "${CMAKE_SOURCE_DIR}/configs/hand" "${CMAKE_CURRENT_BINARY_DIR}/hand_replay" 196)
set_tests_properties("replay/configs/hand/replay.xml" PROPERTIES TIMEOUT 120)
