# Interoperability with another DDS vendor: Plexus (Fast DDS 2.9) against Cyclone DDS 0.10, both
# ways, through cyclone_peer, a small C program on Cyclone's C API. Its type support is generated
# at build time by Cyclone's idlc from the repository's IDL (never committed).
# Debian 12 packages: cyclonedds-dev (libddsc, headers, CMake config CycloneDDS) and
# cyclonedds-tools (idlc; only recommended by cyclonedds-dev, so name it explicitly).
find_package(CycloneDDS CONFIG QUIET)
find_program(PLEXUS_CYCLONE_IDLC idlc)

plexus_test(interop_test SOURCES interop_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp")
add_dependencies(interop_test plexus_cli plexus_std)

if(NOT CycloneDDS_FOUND OR NOT TARGET CycloneDDS::ddsc OR NOT PLEXUS_CYCLONE_IDLC)
  set(missing "")
  if(NOT CycloneDDS_FOUND OR NOT TARGET CycloneDDS::ddsc)
    list(APPEND missing "the CycloneDDS CMake package (cyclonedds-dev)")
  endif()
  if(NOT PLEXUS_CYCLONE_IDLC)
    list(APPEND missing "Cyclone's idlc (cyclonedds-tools)")
  endif()
  list(JOIN missing " and " missing)
  message(STATUS "Cyclone DDS interop tests skipped: ${missing} not found; install cyclonedds-dev "
                 "and cyclonedds-tools (scripts/install-deps.sh) and re-run cmake")
  target_compile_definitions(interop_test PRIVATE
    PLEXUS_CYCLONE_PEER=""
    PLEXUS_CYCLONE_MISSING="${missing} not found when the build was configured")
  return()
endif()

message(STATUS "Cyclone DDS ${CycloneDDS_VERSION} found: building the interop peer (idlc: ${PLEXUS_CYCLONE_IDLC})")
enable_language(C)
idlc_generate(TARGET plexus_cyclone_types
  FILES "${PLEXUS_IDL_DIR}/common.idl" "${PLEXUS_IDL_DIR}/signals.idl"
  INCLUDES "${PLEXUS_IDL_DIR}")

add_executable(cyclone_peer cyclone_peer.c)
set_target_properties(cyclone_peer PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(cyclone_peer PRIVATE plexus_cyclone_types CycloneDDS::ddsc)

target_compile_definitions(interop_test PRIVATE
  PLEXUS_CYCLONE_PEER="$<TARGET_FILE:cyclone_peer>"
  PLEXUS_CYCLONE_MISSING="")
add_dependencies(interop_test cyclone_peer)
