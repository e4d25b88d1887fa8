# Tests of the plexus executable, run as users run it.
add_library(test_lifecycle MODULE plugins/lifecycle_probe_plugin.cpp)
target_link_libraries(test_lifecycle PRIVATE plexus)
set_target_properties(test_lifecycle PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/test_plugins")

# Plugins that misbehave on purpose, for the fault containment tests.
foreach(name misbehaving throwing_constructor)
  add_library(test_${name} MODULE plugins/${name}_plugin.cpp)
  target_link_libraries(test_${name} PRIVATE plexus)
  set_target_properties(test_${name} PROPERTIES
    CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/test_plugins")
endforeach()
plexus_test(fault_test SOURCES fault_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp")
target_compile_definitions(fault_test PRIVATE
  PLEXUS_MISBEHAVING_PLUGIN_FILE="$<TARGET_FILE:test_misbehaving>"
  PLEXUS_THROWING_CONSTRUCTOR_PLUGIN_FILE="$<TARGET_FILE:test_throwing_constructor>")
add_dependencies(fault_test test_misbehaving test_throwing_constructor plexus_cli plexus_std)

plexus_test(dds_peers_test SOURCES dds_peers_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp")
target_compile_definitions(dds_peers_test PRIVATE
  PLEXUS_MISBEHAVING_PLUGIN_FILE="$<TARGET_FILE:test_misbehaving>")
add_dependencies(dds_peers_test test_misbehaving plexus_cli plexus_std)

plexus_test(partition_test SOURCES partition_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp")
add_dependencies(partition_test plexus_cli plexus_std plexus_pneunet)

# Hosts and tools on machines that are network namespaces (tests/support/netns.h).
plexus_test(discovery_test
  SOURCES discovery_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp"
          "${CMAKE_SOURCE_DIR}/tests/support/netns.cpp")
add_dependencies(discovery_test plexus_cli plexus_std)
plexus_test(links_test
  SOURCES links_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp"
          "${CMAKE_SOURCE_DIR}/tests/support/netns.cpp")
add_dependencies(links_test plexus_cli plexus_std)

plexus_test(security_test
  SOURCES security_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp"
          "${CMAKE_SOURCE_DIR}/tests/support/netns.cpp")
add_dependencies(security_test plexus_cli plexus_std)

plexus_test(sim_time_test SOURCES sim_time_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp")
add_dependencies(sim_time_test plexus_cli plexus_std)

# plexus and fastrtps for the SDK and Fast DDS version macros `plexus --version` prints.
plexus_test(plexus_cli_test
  SOURCES plexus_cli_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp"
  LIBRARIES plexus fastrtps)
target_compile_definitions(plexus_cli_test PRIVATE
  PLEXUS_TEST_PLUGIN_FILE="$<TARGET_FILE:test_lifecycle>" PLEXUS_VERSION="${PROJECT_VERSION}")
add_dependencies(plexus_cli_test test_lifecycle plexus_cli plexus_std)

# The DDS tools (docs/tools.md) against live hosts and dds_peer, a plain Fast DDS program.
foreach(verb topic node record play param)
  plexus_test(${verb}_command_test
    SOURCES ${verb}_command_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp"
    LIBRARIES plexus_monitor)
  target_compile_definitions(${verb}_command_test PRIVATE
    PLEXUS_DDS_PEER="$<TARGET_FILE:dds_peer>"
    PLEXUS_DDS_PEER_IDL="${CMAKE_SOURCE_DIR}/tests/tools/dds_peer.idl"
    PLEXUS_TEST_PLUGIN_FILE="$<TARGET_FILE:test_lifecycle>")
  add_dependencies(${verb}_command_test plexus_cli plexus_std dds_peer test_lifecycle)
endforeach()

plexus_test(arguments_test SOURCES arguments_test.cpp "${CMAKE_SOURCE_DIR}/core/src/cli/arguments.cpp"
  LIBRARIES plexus_cli_headers)
plexus_test(json_writer_test
  SOURCES json_writer_test.cpp "${CMAKE_SOURCE_DIR}/core/src/cli/json_writer.cpp"
          "${CMAKE_SOURCE_DIR}/tests/support/process.cpp"
  LIBRARIES plexus_cli_headers plexus_reflect)
plexus_test(component_docs_test
  SOURCES component_docs_test.cpp "${CMAKE_SOURCE_DIR}/core/src/cli/component_docs.cpp"
          "${CMAKE_SOURCE_DIR}/core/src/cli/json_writer.cpp"
          "${CMAKE_SOURCE_DIR}/tests/support/process.cpp"
  LIBRARIES plexus_cli_headers plexus_runtime)

# The component tables of the plugin READMEs are what `plexus plugins TYPE --format markdown`
# prints (scripts/update-plugin-docs.sh), and a drift is reported with the README's line.
add_test(NAME plugin_readmes_match_plexus_plugins
  COMMAND "${CMAKE_SOURCE_DIR}/scripts/update-plugin-docs.sh" --check $<TARGET_FILE:plexus_cli>)
add_test(NAME plugin_readme_drift_is_reported
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/plugin_docs_test.sh" $<TARGET_FILE:plexus_cli>
          "${CMAKE_SOURCE_DIR}/scripts/update-plugin-docs.sh"
          "${CMAKE_SOURCE_DIR}/plugins/std/gain/README.md")

# Bash completion as bash runs it, with topic names from a host on DDS domain 220.
add_test(NAME bash_completion
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/completion_test.sh" $<TARGET_FILE:plexus_cli>
          "${CMAKE_SOURCE_DIR}/core/src/cli/plexus-completion.bash"
          "${CMAKE_SOURCE_DIR}/configs/examples/closed_loop.xml")
set_tests_properties(bash_completion PROPERTIES TIMEOUT 120)
plexus_test(interface_command_test
  SOURCES interface_command_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp")
add_dependencies(interface_command_test plexus_cli plexus_std)

# The CAN tools (docs/can.md, "Tools"): dumps and sends in separate processes on shared virtual
# buses, and the decode of tests/cli/testdata/canopen_bring_up.log.
plexus_test(can_command_test
  SOURCES can_command_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp")
add_dependencies(can_command_test plexus_cli)

# configs/canopen/three_drives_udp.xml against plexus_ipos_sim over the cannelloni tunnel.
plexus_test(canopen_udp_test
  SOURCES canopen_udp_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp")
add_dependencies(canopen_udp_test plexus_cli plexus_std plexus_canopen_plugin plexus_ipos_sim)
# configs/neck/closed_loop_udp.xml against configs/neck/plant_udp.xml: two processes, the
# cannelloni tunnel between them and the inclination over DDS.
plexus_test(neck_udp_test
  SOURCES neck_udp_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp")
add_dependencies(neck_udp_test plexus_cli plexus_std plexus_canopen_plugin plexus_neck
  plexus_orientation)
# plexus check on the CANopen graphs of testdata/canopen/: claims and PDO parameters.
plexus_test(canopen_check_test
  SOURCES canopen_check_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp")
add_dependencies(canopen_check_test plexus_cli plexus_canopen_plugin)

# `plexus launch` and `plexus check SYSTEM` with real `plexus run` children.
plexus_test(launch_command_test
  SOURCES launch_command_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp")
add_dependencies(launch_command_test plexus_cli plexus_std)
# configs/hand/hardware.xml on the wall clock against hand_hub_sim and hand_valve_sim, each a
# process of its own, references over DDS.
plexus_test(hand_hardware_test
  SOURCES hand_hardware_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp")
add_dependencies(hand_hardware_test plexus_cli plexus_std plexus_hand plexus_orientation
  hand_hub_sim hand_valve_sim)
