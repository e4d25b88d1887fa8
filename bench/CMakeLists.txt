# Benchmarks (docs/performance.md; run them all with bench/run.sh, the soak test with
# bench/soak.sh; the executables land in <build>/bench/). Benchmarks are not tests: nothing here is registered with ctest, and nothing
# asserts a speed.
#
#   plexus_bench       plugin with the instrument components (bench/Ping, bench/Echo, ...); its
#                      types are prefixed "bench/" since every host of the build tree scans it
#   plexus_micro_bench Google Benchmark over the executor API (in-process hop, step overhead), the
#                      reflection codec (decoding a sample without its generated type) and the
#                      orientation estimators (one 9D update each)
#   control_bench      Google Benchmark of one control step: std/FractionalPi's law with each
#                      discretisation against std/Pid's integer-order PI, in the same loop
#   hand_cycle_bench   Google Benchmark of the pneumatic hand's 100 Hz cycle: five
#                      orientation/FingerMekf, hand/JointAngles and hand/TrackingControl as
#                      configs/hand/closed_loop.xml configures them, on the simulated hand's samples
#   raw_pingpong       raw Fast DDS ping-pong with Plexus' QoS, the baseline of the DDS hop
#   bare_loop          bare clock_nanosleep 1 kHz loop, the baseline of the jitter benchmark
#   wake_latency       one eventfd/epoll thread wake-up, the floor of a thread hop
#   raw_soak           raw Fast DDS counterpart of bench/soak.sh
#   fault_bench        crash-to-safe-value and dead-peer times between real processes (needs the
#                      test plugin test/Misbehaving, so only with PLEXUS_BUILD_TESTS)

find_package(benchmark REQUIRED)

set(PLEXUS_BENCH_IDL "${CMAKE_CURRENT_SOURCE_DIR}/idl/bench.idl")

# The message, for Plexus code: plexus::bench::Sample64 as <plexus/bench/bench.h>.
plexus_add_idl(plexus_bench_msgs FILES "${PLEXUS_BENCH_IDL}" PREFIX plexus/bench)

plexus_add_plugin(plexus_bench
  SOURCES
    plugin/plugin.cpp
    plugin/ping_pong.cpp
    plugin/period_probe.cpp
    plugin/soak.cpp
  IDL plexus_bench_msgs)
target_include_directories(plexus_bench PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

# In-process benchmarks against the executor's and the reflection codec's private APIs.
add_executable(plexus_micro_bench micro/executor_bench.cpp micro/cdr_decode_bench.cpp
  micro/orientation_bench.cpp)
target_link_libraries(plexus_micro_bench PRIVATE plexus_runtime plexus_bench_msgs
  plexus_orientation_estimation benchmark::benchmark)
# The orientation estimators' samples: a committed BROAD excerpt, always in the tree.
set(broad_excerpt
  "${CMAKE_SOURCE_DIR}/plugins/orientation/testdata/broad/07_undisturbed_fast_rotation_B_excerpt.csv")
target_compile_definitions(plexus_micro_bench PRIVATE PLEXUS_BROAD_EXCERPT="${broad_excerpt}")
target_include_directories(plexus_micro_bench PRIVATE
  "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_SOURCE_DIR}/tests")

add_executable(control_bench micro/fractional_pi_bench.cpp)
target_link_libraries(control_bench PRIVATE plexus_std_fractional_pi benchmark::benchmark)

# The hand's estimation and control per 100 Hz cycle, on configs/hand/closed_loop.xml as loaded by
# the host's graph reader (docs/performance.md, "The pneumatic hand").
add_executable(hand_cycle_bench micro/hand_cycle_bench.cpp)
target_include_directories(hand_cycle_bench PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(hand_cycle_bench PRIVATE plexus_graph plexus_hand_simulated_hand
  plexus_hand_joint_angles plexus_hand_tracking_control plexus_orientation_components
  plexus_std_components plexus_testing benchmark::benchmark)
target_compile_definitions(hand_cycle_bench PRIVATE
  PLEXUS_HAND_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs/hand")

# The raw baseline uses fastddsgen's own PubSubType for the same IDL, without any Plexus code:
# its own generation, since plexus_add_idl compiles only the type classes.
set(raw_generated "${CMAKE_CURRENT_BINARY_DIR}/raw_generated")
file(MAKE_DIRECTORY "${raw_generated}")
set(raw_sources "")
foreach(stem bench common)
  list(APPEND raw_sources "${raw_generated}/${stem}.cxx" "${raw_generated}/${stem}PubSubTypes.cxx")
endforeach()
# Its own temporary directory, as tests/tools/CMakeLists.txt says why.
set(raw_temporary "${CMAKE_CURRENT_BINARY_DIR}/raw_fastddsgen_tmp")
add_custom_command(
  OUTPUT ${raw_sources}
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${raw_temporary}"
  COMMAND "${PLEXUS_FASTDDSGEN}" -replace -d "${raw_generated}" -t "${raw_temporary}"
          -I "${CMAKE_CURRENT_SOURCE_DIR}/idl" -I "${PLEXUS_IDL_DIR}" "${PLEXUS_BENCH_IDL}"
          > "${raw_generated}/fastddsgen.log"
  DEPENDS "${PLEXUS_BENCH_IDL}" "${PLEXUS_IDL_DIR}/common.idl"
  COMMENT "fastddsgen bench.idl (with PubSubTypes, for raw_pingpong)"
  VERBATIM)
add_library(raw_bench_types OBJECT ${raw_sources})
target_include_directories(raw_bench_types PUBLIC "${raw_generated}")
target_link_libraries(raw_bench_types PUBLIC fastcdr fastrtps)
target_compile_options(raw_bench_types PRIVATE -w)

add_executable(raw_pingpong raw/raw_pingpong.cpp)
target_link_libraries(raw_pingpong PRIVATE raw_bench_types Threads::Threads)
target_include_directories(raw_pingpong PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(bare_loop raw/bare_loop.cpp)
target_include_directories(bare_loop PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(wake_latency raw/wake_latency.cpp)
target_include_directories(wake_latency PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(wake_latency PRIVATE Threads::Threads)

add_executable(raw_soak raw/raw_soak.cpp)
target_link_libraries(raw_soak PRIVATE raw_bench_types Threads::Threads)
target_include_directories(raw_soak PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

if(TARGET test_misbehaving)
  add_executable(fault_bench fault/fault_bench.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp")
  target_link_libraries(fault_bench PRIVATE plexus_runtime)
  target_include_directories(fault_bench PRIVATE "${CMAKE_SOURCE_DIR}/tests")
  add_dependencies(fault_bench test_misbehaving plexus_cli plexus_std)
endif()

# CAN and CANopen (docs/performance.md, "CAN and CANopen"; all of it with bench/canopen.sh):
#   canopen_bench  Google Benchmark: the master's cost per SYNC cycle with 3 and 32 drives, in
#                  process on a lockstep virtual bus with simulated iPOS drives answering
#   can_latency    SYNC to TPDO answer through the virtual bus (in process and shared between two
#                  processes) and the cannelloni tunnel, against a raw UDP ping-pong of the same
#                  datagram sizes
add_executable(canopen_bench can/canopen_bench.cpp)
target_include_directories(canopen_bench PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(canopen_bench PRIVATE plexus_canopen_components plexus_canopen_ipos_sim
  plexus_testing benchmark::benchmark)

add_executable(can_latency can/can_latency.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp")
target_include_directories(can_latency PRIVATE
  "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_SOURCE_DIR}/tests")
target_link_libraries(can_latency PRIVATE plexus_can)
