# The layers of docs/architecture.md are enforced by the build. Each probe is a one-line source
# including one header, compiled against one layer's target: "refused" probes must fail with the
# compiler naming the header, "allowed" probes (the controls) must compile, so a probe that fails
# for another reason fails its test.
#
# A probe runs the compiler itself, with the include directories and definitions the layer's
# target passes to whoever links it (evaluated transitively, as for a linking target). It does not
# build a target of this tree: that would relink whatever the build thinks out of date, under the
# other tests loading those libraries at the same moment.
function(plexus_layering_probe name layer header expectation)
  set(source "${CMAKE_CURRENT_BINARY_DIR}/${name}.cpp")
  file(CONFIGURE OUTPUT "${source}" CONTENT "#include \"${header}\"\n")
  # The compiler's own include directory stays implicit: named with -I it would break the
  # #include_next of the C++ library's headers.
  set(includes "$<FILTER:$<TARGET_PROPERTY:${layer},INTERFACE_INCLUDE_DIRECTORIES>,EXCLUDE,^/usr/include/?$>")
  set(definitions "$<TARGET_PROPERTY:${layer},INTERFACE_COMPILE_DEFINITIONS>")
  add_test(NAME layering/${name}
           COMMAND "${CMAKE_CXX_COMPILER}" -std=c++20 -fsyntax-only
                   "$<$<BOOL:${includes}>:-I$<JOIN:${includes},;-I>>"
                   "$<$<BOOL:${definitions}>:-D$<JOIN:${definitions},;-D>>"
                   "${source}"
           COMMAND_EXPAND_LISTS)
  set_tests_properties(layering/${name} PROPERTIES TIMEOUT 120)
  if(expectation STREQUAL "refused")
    set_tests_properties(layering/${name} PROPERTIES
      PASS_REGULAR_EXPRESSION "${header}: No such file or directory")
  endif()
endfunction()

plexus_layering_probe(monitor_sees_reflect plexus_monitor reflect/type.h allowed)
plexus_layering_probe(monitor_sees_util plexus_monitor util/text_distance.h allowed)
plexus_layering_probe(monitor_cannot_see_cli plexus_monitor cli/arguments.h refused)
plexus_layering_probe(monitor_cannot_see_graph plexus_monitor graph/graph_spec.h refused)
plexus_layering_probe(monitor_cannot_see_runtime plexus_monitor runtime/host.h refused)
plexus_layering_probe(graph_sees_util plexus_graph util/text_file.h allowed)
plexus_layering_probe(graph_cannot_see_runtime plexus_graph runtime/executor.h refused)
plexus_layering_probe(graph_cannot_see_reflect plexus_graph reflect/type.h refused)
plexus_layering_probe(runtime_sees_base_internals plexus_runtime component_instance.h allowed)
plexus_layering_probe(runtime_cannot_see_testrun plexus_runtime testrun/runner.h refused)
plexus_layering_probe(runtime_cannot_see_monitor plexus_runtime monitor/mcap.h refused)
plexus_layering_probe(runtime_cannot_see_cli plexus_runtime cli/host_services.h refused)
plexus_layering_probe(launch_sees_graph plexus_launch graph/xml_reader.h allowed)
plexus_layering_probe(launch_cannot_see_runtime plexus_launch runtime/host.h refused)
plexus_layering_probe(launch_cannot_see_cli plexus_launch cli/arguments.h refused)
plexus_layering_probe(reflect_cannot_see_util plexus_reflect util/text_file.h refused)
plexus_layering_probe(sdk_sees_its_headers plexus plexus/component.h allowed)
plexus_layering_probe(sdk_cannot_see_base_internals plexus component_instance.h refused)
plexus_layering_probe(sdk_cannot_see_reflect plexus reflect/type.h refused)
# The test helpers use base internals privately: a plugin's test sees only plexus/testing/.
plexus_layering_probe(testing_sees_its_headers plexus_testing plexus/testing/captured_log.h allowed)
plexus_layering_probe(testing_hides_base_internals plexus_testing log_service.h refused)

# What a plugin's link line carries: libplexus, libplexus_reflect for SampleText, libplexus_can
# and libplexus_canopen for a CAN bus, never Fast DDS (whose headers and libraries stay the
# runtime's business). Each plugin records libplexus among its needed libraries, so it loads
# wherever libplexus is found, not only into a process that happens to have loaded it first.
foreach(binary plexus plexus_reflect plexus_can plexus_canopen plexus_std plexus_pneunet
               plexus_orientation plexus_canopen_plugin)
  set(required "")
  if(binary MATCHES "^plexus_(std|pneunet|orientation|canopen_plugin)$")
    set(required "-DREQUIRED=libplexus.so")
  endif()
  add_test(NAME layering/no_fast_dds_needed_by_${binary}
           COMMAND "${CMAKE_COMMAND}" "-DBINARY=$<TARGET_FILE:${binary}>" ${required}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/needed_libraries.cmake")
endforeach()
# The control: the host executable does need Fast DDS, and the check says so (by its message, so
# that a check failing for another reason fails this test).
add_test(NAME layering/fast_dds_needed_by_the_host
         COMMAND "${CMAKE_COMMAND}" "-DBINARY=$<TARGET_FILE:plexus_cli>"
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/needed_libraries.cmake")
set_tests_properties(layering/fast_dds_needed_by_the_host PROPERTIES
  PASS_REGULAR_EXPRESSION "needs Fast DDS \\(libfastrtps\\)")
