# Fuzz targets (docs/testing.md, "Fuzzing"): one source per fuzzed entry point, each defining
# LLVMFuzzerTestOneInput over the real layer code (the object libraries, never copies).
#   PLEXUS_FUZZ=ON (clang, scripts/fuzz.sh builds build-fuzz): <name>_fuzz, a libFuzzer executable,
#     and fuzz_seeds, which writes the seeds that are not repository files.
#   Every build with tests: <name>_fuzz_replay runs the target on each committed input of
#     corpus/<name> and regressions/<name>, as the ctest test fuzz/<name>, so that an input that
#     once failed keeps being run.
# The layers the entry points parse with (core/CMakeLists.txt): the parsers' targets link no
# runtime (Fast DDS bridge, executor, plugin loader) beyond what the test runner needs.
add_library(plexus_fuzz_layers INTERFACE)
target_link_libraries(plexus_fuzz_layers INTERFACE plexus_graph plexus_testrun plexus_monitor)

# What every target uses.
add_library(plexus_fuzz_support OBJECT fuzz_support.cpp)
target_link_libraries(plexus_fuzz_support PUBLIC plexus_fuzz_layers)
target_compile_definitions(plexus_fuzz_support PUBLIC PLEXUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(plexus_fuzz_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")

# The CAN backends' own headers (core/src/can: candump_format.h, cannelloni_bus.h), as the CAN
# tests see them.
set(PLEXUS_FUZZ_CAN_VIEW "${CMAKE_BINARY_DIR}/core/layer_views/plexus_can")

function(plexus_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBRARIES" ${ARGN})
  set(executables)
  if(PLEXUS_FUZZ)
    add_executable(${name}_fuzz ${name}_fuzz.cpp)
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
    list(APPEND executables ${name}_fuzz)
  endif()
  if(PLEXUS_BUILD_TESTS)
    add_executable(${name}_fuzz_replay ${name}_fuzz.cpp corpus_main.cpp)
    list(APPEND executables ${name}_fuzz_replay)
    add_test(NAME fuzz/${name}
             COMMAND ${name}_fuzz_replay "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}"
                     "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}")
    set_tests_properties(fuzz/${name} PROPERTIES TIMEOUT 120)
  endif()
  foreach(executable IN LISTS executables)
    target_link_libraries(${executable} PRIVATE plexus_fuzz_support ${ARG_LIBRARIES})
    target_include_directories(${executable} PRIVATE "${PLEXUS_FUZZ_CAN_VIEW}")
  endforeach()
endfunction()

plexus_fuzz_target(graph_loader)
plexus_fuzz_target(test_file)
plexus_fuzz_target(mcap_reader)
plexus_fuzz_target(cdr_decoder)
plexus_fuzz_target(idl_parser)
plexus_fuzz_target(value_text)
plexus_fuzz_target(rig_protocol LIBRARIES plexus_pneunet_components)
plexus_fuzz_target(candump_line LIBRARIES plexus_can)
plexus_fuzz_target(cannelloni LIBRARIES plexus_can)
plexus_fuzz_target(canopen_describe LIBRARIES plexus_canopen)
plexus_fuzz_target(sdo_server LIBRARIES plexus_canopen)
plexus_fuzz_target(sdo_client LIBRARIES plexus_canopen)
plexus_fuzz_target(ipos_sim LIBRARIES plexus_canopen_ipos_sim plexus_can)
plexus_fuzz_target(imu_protocol LIBRARIES plexus_neck_imu_link)
plexus_fuzz_target(valve_protocol LIBRARIES plexus_hand_valve_terminal)
plexus_fuzz_target(hub_protocol LIBRARIES plexus_hand_sensor_hub)
plexus_fuzz_target(bno055_uart LIBRARIES plexus_hand_bno055_sim)

if(PLEXUS_FUZZ)
  add_executable(fuzz_seeds fuzz_seeds.cpp)
  target_link_libraries(fuzz_seeds PRIVATE plexus_fuzz_support plexus_pneunet_components
                        plexus_neck_imu_link plexus_hand_valve_terminal plexus_hand_sensor_hub plexus_can plexus_canopen)
  target_include_directories(fuzz_seeds PRIVATE "${PLEXUS_FUZZ_CAN_VIEW}")
  add_custom_target(plexus_fuzz_all DEPENDS fuzz_seeds graph_loader_fuzz test_file_fuzz
                    mcap_reader_fuzz cdr_decoder_fuzz idl_parser_fuzz value_text_fuzz
                    rig_protocol_fuzz candump_line_fuzz cannelloni_fuzz canopen_describe_fuzz
                    sdo_server_fuzz sdo_client_fuzz ipos_sim_fuzz imu_protocol_fuzz
                    valve_protocol_fuzz hub_protocol_fuzz bno055_uart_fuzz)
endif()
