# Each layer of docs/architecture.md ("Layers") is a target that sees only what it may use, as
# Drake's per-library dependencies do. A layer's sources include other layers' headers as
# "<layer>/<file>.h" through the include directory of a layer they link, and each layer exports an
# include directory holding only itself (layer_views/<layer>, a symlink to its source folder), so
# including a layer one does not link fails to compile ("No such file") and calling one fails to
# link. The dependencies (docs/architecture.md draws them):
#   plexus          the SDK runtime, what plugins link: component API, parameters, logging, IDL
#                   registry, topic buffers, the lifecycle boundary, the message types. Fast CDR
#                   only: no Fast DDS on a plugin's link line.
#   plexus_reflect  IDL text -> type layouts, generic CDR decoding, SampleText; a library of its
#                   own, which plugins that turn samples into text link (std/CsvRecorder).
#   plexus_can      the CAN bus interface and its backends (SocketCAN, virtual, UDP tunnel,
#                   candump files), opened from a URL        <- plexus
#   plexus_canopen  the CANopen protocol layer (CiA 301/402), pure  <- plexus
#   plexus_util     shared utilities: users' text files, did-you-mean, DDS identity strings.
#   plexus_graph    graph XML loading and validation              <- plexus, util
#   plexus_runtime  plugin loader, executor, clocks, DDS bridge, host  <- base internals, graph,
#                                                                      reflect, util, Fast DDS
#   plexus_testrun  config-driven integration tests               <- runtime
#   plexus_launch   system files, their check, `plexus launch`'s processes  <- graph, util
#   plexus_monitor  the DDS tools' library: discovery, QoS, MCAP   <- reflect, util, Fast DDS
#   plexus_testing  the SDK's helpers for plugins' unit tests      <- plexus, base internals
#   plexus_cli      the plexus executable                          <- everything
set(PLEXUS_LAYER_VIEWS "${CMAKE_CURRENT_BINARY_DIR}/layer_views")

# plexus_layer_view(<target> <visibility> <entries>...): <target> sees the entries of core/src
# (folders, or the files of base's own internals) under layer_views/<target>.
function(plexus_layer_view target visibility)
  set(view "${PLEXUS_LAYER_VIEWS}/${target}")
  file(MAKE_DIRECTORY "${view}")
  foreach(entry IN LISTS ARGN)
    file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}/src/${entry}" "${view}/${entry}" SYMBOLIC)
  endforeach()
  target_include_directories(${target} ${visibility} "$<BUILD_INTERFACE:${view}>")
endfunction()

function(plexus_static_layer target)
  add_library(${target} STATIC ${ARGN})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# The core message vocabulary (plexus::msg), built into libplexus.
plexus_add_idl(plexus_msgs FILES ${PLEXUS_IDL_FILES} PREFIX plexus/msg)

# base's private headers: what the host-side layers use of base (the lifecycle boundary, the log
# service, the step record), never installed.
set(PLEXUS_BASE_INTERNAL_HEADERS
  component_access.h component_instance.h log_service.h step_record.h)
add_library(plexus_base OBJECT
  src/component.cpp
  src/parameters.cpp
  src/log.cpp
  src/idl_registry.cpp
  src/topic_buffer.cpp
  src/component_instance.cpp)
set_target_properties(plexus_base PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(plexus_base PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/plexus_msgs_generated>")
plexus_layer_view(plexus_base PRIVATE ${PLEXUS_BASE_INTERNAL_HEADERS})
target_link_libraries(plexus_base PUBLIC fastcdr Threads::Threads)
add_dependencies(plexus_base plexus_msgs)

add_library(plexus SHARED $<TARGET_OBJECTS:plexus_msgs> $<TARGET_OBJECTS:plexus_base>)
target_include_directories(plexus PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/plexus_msgs_generated>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(plexus PUBLIC fastcdr PRIVATE Threads::Threads)
# The soname changes with the SDK's ABI major, as plugins do (docs/sdk.md). Hosts look for plugins
# in plexus/plugins next to this library, wherever it is (plugin_loader.h).
set_target_properties(plexus PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib"
  VERSION "${PLEXUS_SDK_VERSION}"
  SOVERSION "${PLEXUS_ABI_MAJOR}")
# Plugins name the SDK the same way in tree and out of tree (PlexusFunctions.cmake).
add_library(Plexus::plexus ALIAS plexus)

add_library(plexus_base_internal INTERFACE)
plexus_layer_view(plexus_base_internal INTERFACE ${PLEXUS_BASE_INTERNAL_HEADERS})
target_link_libraries(plexus_base_internal INTERFACE plexus)

plexus_static_layer(plexus_util
  src/util/text_file.cpp
  src/util/text_distance.cpp
  src/util/dds_identity.cpp
  src/util/dds_discovery.cpp
  src/util/dds_security.cpp
  src/util/wait_status.cpp)
plexus_layer_view(plexus_util PUBLIC util)
target_link_libraries(plexus_util PUBLIC plexus PRIVATE fastrtps)

add_library(plexus_reflect SHARED
  src/reflect/type.cpp
  src/reflect/idl_parser.cpp
  src/reflect/cdr_decoder.cpp
  src/reflect/fields.cpp
  src/reflect/idl_writer.cpp
  src/reflect/value_text.cpp
  src/reflect/key_hash.cpp
  src/reflect/md5.cpp
  src/reflect/utf8.cpp
  src/sample_text.cpp)
plexus_layer_view(plexus_reflect PUBLIC reflect)
# No Fast DDS: plugins link this library, and a plugin's process loads Fast DDS only with the host.
target_link_libraries(plexus_reflect PUBLIC plexus PRIVATE yaml-cpp md)
set_target_properties(plexus_reflect PROPERTIES
  EXPORT_NAME reflect
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib"
  VERSION "${PLEXUS_SDK_VERSION}"
  SOVERSION "${PLEXUS_ABI_MAJOR}")
add_library(Plexus::reflect ALIAS plexus_reflect)

# Plexus::can, the SDK's CAN bus (plexus/can/*.h): the Bus interface and its backends, opened
# from a URL. A library of its own, linked by the plugins that talk CAN and by the CLI's can verbs;
# no Fast DDS.
add_library(plexus_can SHARED
  src/can/bus.cpp
  src/can/candump_bus.cpp
  src/can/candump_format.cpp
  src/can/cannelloni_bus.cpp
  src/can/open.cpp
  src/can/socketcan_bus.cpp
  src/can/url_options.cpp
  src/can/virtual_bus.cpp)
plexus_layer_view(plexus_can PRIVATE can)
target_link_libraries(plexus_can PUBLIC plexus PRIVATE Threads::Threads)
set_target_properties(plexus_can PROPERTIES
  EXPORT_NAME can
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib"
  VERSION "${PLEXUS_SDK_VERSION}"
  SOVERSION "${PLEXUS_ABI_MAJOR}")
add_library(Plexus::can ALIAS plexus_can)

# Plexus::canopen, the SDK's CANopen protocol layer (plexus/canopen/*.h): COB-IDs, NMT and
# heartbeat, EMCY, SDO client and server over an object dictionary, PDO mapping and
# configuration, the CiA 402 state machine. Pure: frames in and out, time as arguments, no I/O,
# no threads; the master, the drive component and the simulated drive build on it.
add_library(plexus_canopen SHARED
  src/canopen/cob_id.cpp
  src/canopen/nmt.cpp
  src/canopen/emcy.cpp
  src/canopen/sdo.cpp
  src/canopen/od.cpp
  src/canopen/sdo_client.cpp
  src/canopen/sdo_server.cpp
  src/canopen/pdo.cpp
  src/canopen/cia402.cpp
  src/canopen/describe.cpp)
target_link_libraries(plexus_canopen PUBLIC plexus)
set_target_properties(plexus_canopen PROPERTIES
  EXPORT_NAME canopen
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib"
  VERSION "${PLEXUS_SDK_VERSION}"
  SOVERSION "${PLEXUS_ABI_MAJOR}")
add_library(Plexus::canopen ALIAS plexus_canopen)

plexus_static_layer(plexus_graph
  src/graph/graph_spec.cpp
  src/graph/component_schema.cpp
  src/graph/graph_xml.cpp
  src/graph/xml_reader.cpp
  src/graph/validator.cpp)
plexus_layer_view(plexus_graph PUBLIC graph)
target_link_libraries(plexus_graph PUBLIC plexus plexus_util PRIVATE tinyxml2::tinyxml2)

plexus_static_layer(plexus_runtime
  src/runtime/plugin_loader.cpp
  src/runtime/shared_object_file.cpp
  src/runtime/executor.cpp
  src/runtime/periodic_schedule.cpp
  src/runtime/step_watchdog.cpp
  src/runtime/cycle_clock.cpp
  src/runtime/dds_settings.cpp
  src/runtime/dds_bridge.cpp
  src/runtime/standby_writers.cpp
  src/runtime/host.cpp
  src/runtime/parameter_service.cpp
  src/runtime/parameter_server.cpp
  src/runtime/diagnostics_publisher.cpp)
plexus_layer_view(plexus_runtime PUBLIC runtime)
target_link_libraries(plexus_runtime
  PUBLIC plexus_base_internal plexus_graph plexus_reflect plexus_util fastrtps
  PRIVATE ${CMAKE_DL_LIBS})

plexus_static_layer(plexus_testrun
  src/testrun/test_spec.cpp
  src/testrun/test_file.cpp
  src/testrun/instruments.cpp
  src/testrun/assertions.cpp
  src/testrun/launch.cpp
  src/testrun/runner.cpp
  src/testrun/report.cpp)
plexus_layer_view(plexus_testrun PUBLIC testrun)
target_link_libraries(plexus_testrun PUBLIC plexus_runtime PRIVATE tinyxml2::tinyxml2 yaml-cpp)

plexus_static_layer(plexus_launch
  src/launch/system_xml.cpp
  src/launch/system_check.cpp
  src/launch/launcher.cpp
  src/launch/keystore.cpp)
plexus_layer_view(plexus_launch PUBLIC launch)
target_link_libraries(plexus_launch PUBLIC plexus_graph plexus_util PRIVATE tinyxml2::tinyxml2)

plexus_static_layer(plexus_monitor
  src/monitor/domain_view.cpp
  src/monitor/dds_qos.cpp
  src/monitor/raw_endpoints.cpp
  src/monitor/type_catalog.cpp
  src/monitor/type_discovery.cpp
  src/monitor/qos_match.cpp
  src/monitor/expectation.cpp
  src/monitor/topic_statistics.cpp
  src/monitor/mcap.cpp)
plexus_layer_view(plexus_monitor PUBLIC monitor)
target_link_libraries(plexus_monitor PUBLIC plexus_reflect plexus_util fastrtps
                                     PRIVATE ZLIB::ZLIB)

# Plexus::testing, the SDK's helpers for plugins' unit tests (plexus/testing/*.h): the component
# harness, the allocation counter and log capture. A static library of its own, since the
# counter replaces the global operator new and delete of the executable it is linked into, which
# the host must not have. The harness drives a ComponentInstance and the log capture takes the log
# service's sink: base internals, private to the build (not installed, nor seen by its users).
plexus_static_layer(plexus_testing
  src/testing/component_harness.cpp
  src/testing/allocation_counter.cpp
  src/testing/captured_log.cpp)
target_link_libraries(plexus_testing PUBLIC plexus PRIVATE $<BUILD_INTERFACE:plexus_base_internal>)
set_target_properties(plexus_testing PROPERTIES
  EXPORT_NAME testing
  ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
add_library(Plexus::testing ALIAS plexus_testing)

# `plexus new plugin` carries the plugin templates (sdk/templates/plugin) in the executable.
file(GLOB PLEXUS_PLUGIN_TEMPLATES CONFIGURE_DEPENDS "${PLEXUS_PLUGIN_TEMPLATE_DIR}/*.in")
set(PLEXUS_EMBEDDED_TEMPLATES "${CMAKE_CURRENT_BINARY_DIR}/plugin_templates.cpp")
add_custom_command(
  OUTPUT "${PLEXUS_EMBEDDED_TEMPLATES}"
  COMMAND "${CMAKE_COMMAND}" "-DOUTPUT=${PLEXUS_EMBEDDED_TEMPLATES}"
          "-DTEMPLATE_DIR=${PLEXUS_PLUGIN_TEMPLATE_DIR}"
          -P "${CMAKE_SOURCE_DIR}/cmake/PlexusEmbedTemplates.cmake"
  DEPENDS ${PLEXUS_PLUGIN_TEMPLATES} "${CMAKE_SOURCE_DIR}/cmake/PlexusEmbedTemplates.cmake"
  COMMENT "embedding the plugin templates"
  VERBATIM)

add_executable(plexus_cli
  src/cli/main.cpp
  src/cli/arguments.cpp
  src/cli/can_command.cpp
  src/cli/commands.cpp
  src/cli/completion.cpp
  src/cli/component_docs.cpp
  src/cli/interface_command.cpp
  src/cli/launch_command.cpp
  src/cli/json_writer.cpp
  src/cli/graph_loading.cpp
  src/cli/new_command.cpp
  src/cli/test_command.cpp
  src/cli/tool_options.cpp
  src/cli/topic_command.cpp
  src/cli/node_command.cpp
  src/cli/record_command.cpp
  src/cli/play_command.cpp
  src/cli/param_command.cpp
  src/cli/security_command.cpp
  src/cli/host_services.cpp
  src/cli/supervisor.cpp
  src/cli/verbs.cpp
  "${PLEXUS_EMBEDDED_TEMPLATES}")
target_link_libraries(plexus_cli PRIVATE plexus_testrun plexus_launch plexus_monitor plexus_can
                                         plexus_canopen)
plexus_layer_view(plexus_cli PRIVATE cli can)  # can: candump_format.h, url_options.h
target_compile_definitions(plexus_cli PRIVATE PLEXUS_VERSION="${PROJECT_VERSION}")
set_target_properties(plexus_cli PROPERTIES
  OUTPUT_NAME plexus
  EXPORT_NAME host
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin"
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
add_executable(Plexus::host ALIAS plexus_cli)
# The CLI's own headers, for the tests of its argument parser (tests/cli/arguments_test.cpp).
add_library(plexus_cli_headers INTERFACE)
plexus_layer_view(plexus_cli_headers INTERFACE cli)
target_link_libraries(plexus_cli_headers INTERFACE plexus)  # arguments.h returns plexus::Result
