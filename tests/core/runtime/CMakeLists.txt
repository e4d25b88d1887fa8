# Tests of core/src/runtime and of the plexus executable.

# Test plugins, each in a directory of its own (outside the build tree's plugin directory, which
# hosts scan), for the loader's refusals.
set(PLEXUS_TEST_PLUGIN_DIR "${CMAKE_CURRENT_BINARY_DIR}/test_plugins")
set(test_plugin_targets "")
# plexus_test_plugin(<name> <source> [definitions...]): test_<name>, a plugin module in a directory
# of its own.
function(plexus_test_plugin name source)
  set(target test_${name})
  add_library(${target} MODULE ${source})
  if(ARGN)
    target_compile_definitions(${target} PRIVATE ${ARGN})
  endif()
  target_link_libraries(${target} PRIVATE plexus)
  set_target_properties(${target} PROPERTIES
    CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY "${PLEXUS_TEST_PLUGIN_DIR}/${target}")
  set(test_plugin_targets ${test_plugin_targets} ${target} PARENT_SCOPE)
endfunction()

foreach(name good duplicate other_abi unresolved)
  plexus_test_plugin(${name} plugins/${name}_plugin.cpp)
endforeach()
plexus_test_plugin(not_a_plugin plugins/not_a_plugin.cpp)
# Plugins whose descriptors claim another compiler identification (plugins/compiler_claims.h).
foreach(claim point_release other_major other_standard_library_abi other_compiler)
  plexus_test_plugin(${claim} plugins/claimed_compiler_plugin.cpp PLEXUS_TEST_CLAIM="${claim}")
endforeach()
# A component that claims a resource, in a plugin of this SDK and in one that says ABI 3.0.
plexus_test_plugin(claiming plugins/claiming_plugin.cpp)
plexus_test_plugin(claiming_abi_3_0 plugins/claiming_plugin.cpp PLEXUS_TEST_ABI_3_0)

plexus_test(executor_test SOURCES executor_test.cpp LIBRARIES plexus_runtime plexus_testing)
plexus_test(plugin_loader_test SOURCES plugin_loader_test.cpp LIBRARIES plexus_runtime ${CMAKE_DL_LIBS})
target_compile_definitions(plugin_loader_test PRIVATE
  PLEXUS_TEST_PLUGIN_DIR="${PLEXUS_TEST_PLUGIN_DIR}")
add_dependencies(plugin_loader_test ${test_plugin_targets})
plexus_test(host_test SOURCES host_test.cpp LIBRARIES plexus_runtime plexus_testing)
target_compile_definitions(host_test PRIVATE PLEXUS_BUILD_PLUGIN_DIR="${PLEXUS_PLUGIN_OUTPUT_DIR}")
add_dependencies(host_test plexus_std)
# core/src/step_record.h is base's, but the watchdog and the executor race on it: tested here, in
# the ThreadSanitizer subset (scripts/sanitize.sh).
plexus_test(step_record_test SOURCES step_record_test.cpp LIBRARIES plexus_base_internal)
plexus_test(periodic_schedule_test SOURCES periodic_schedule_test.cpp LIBRARIES plexus_runtime)
plexus_test(parameter_service_test SOURCES parameter_service_test.cpp
  LIBRARIES plexus_runtime plexus_testing)
target_compile_definitions(parameter_service_test PRIVATE
  PLEXUS_BUILD_PLUGIN_DIR="${PLEXUS_PLUGIN_OUTPUT_DIR}")
add_dependencies(parameter_service_test plexus_std)
plexus_test(dds_bridge_test SOURCES dds_bridge_test.cpp LIBRARIES plexus_runtime)
