# The two build functions a plugin needs, in tree and out of tree (the SDK installs this file).
#
#   plexus_add_idl(<target> FILES a.idl b.idl [PREFIX my/msg] [INCLUDE_DIRS dir ...])
#     Compiles IDL files with fastddsgen at build time (never committed: its output differs on
#     every run) into an OBJECT library <target>. Generated headers are included as
#     <PREFIX/name.h> (PREFIX defaults to <target>). The IDL text is embedded too, for tools that
#     need it (recording schemas, echo). Plexus' own IDL directory is always on the include path,
#     so `#include "common.idl"` finds plexus::msg::SampleHeader.
#
#   plexus_add_plugin(<target> SOURCES ... [IDL <idl target> ...] [LIBRARIES ...])
#     A shared object the host can load: hidden symbols but the descriptor, linked to libplexus,
#     written to the build tree's plugin directory (searched by a host in the same build tree).

find_program(PLEXUS_FASTDDSGEN fastddsgen REQUIRED)
set(PLEXUS_FUNCTIONS_DIR "${CMAKE_CURRENT_LIST_DIR}")

function(plexus_add_idl target)
  cmake_parse_arguments(ARG "" "PREFIX" "FILES;INCLUDE_DIRS" ${ARGN})
  if(NOT ARG_PREFIX)
    set(ARG_PREFIX "${target}")
  endif()
  set(root "${CMAKE_CURRENT_BINARY_DIR}/${target}_generated")
  set(out "${root}/${ARG_PREFIX}")
  file(MAKE_DIRECTORY "${out}")
  set(sources "")
  set(all_idl "")
  foreach(idl IN LISTS ARG_FILES)
    get_filename_component(idl "${idl}" ABSOLUTE)
    get_filename_component(stem "${idl}" NAME_WE)
    get_filename_component(idl_dir "${idl}" DIRECTORY)
    # fastddsgen 2.3 spins forever when given the same -I directory twice.
    set(include_dirs "${idl_dir}" ${ARG_INCLUDE_DIRS} "${PLEXUS_IDL_DIR}")
    list(REMOVE_DUPLICATES include_dirs)
    set(include_flags "")
    foreach(dir IN LISTS include_dirs)
      list(APPEND include_flags -I "${dir}")
    endforeach()
    add_custom_command(
      OUTPUT "${out}/${stem}.cxx" "${out}/${stem}.h"
      COMMAND "${PLEXUS_FASTDDSGEN}" -replace -d "${out}" ${include_flags}
              "${idl}" > "${out}/${stem}.fastddsgen.log"
      DEPENDS "${idl}" ${ARG_FILES}
      COMMENT "fastddsgen ${stem}.idl"
      VERBATIM)
    list(APPEND sources "${out}/${stem}.cxx")
    list(APPEND all_idl "${idl}")
  endforeach()
  set(embedded "${root}/${target}_idl_text.cpp")
  add_custom_command(
    OUTPUT "${embedded}"
    COMMAND "${CMAKE_COMMAND}" -DOUTPUT=${embedded} "-DFILES=${all_idl}"
            -P "${PLEXUS_FUNCTIONS_DIR}/PlexusEmbedIdl.cmake"
    DEPENDS ${all_idl} "${PLEXUS_FUNCTIONS_DIR}/PlexusEmbedIdl.cmake"
    COMMENT "embedding IDL text of ${target}"
    VERBATIM)
  add_library(${target} OBJECT ${sources} "${embedded}")
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} PUBLIC "$<BUILD_INTERFACE:${root}>")
  target_link_libraries(${target} PUBLIC fastcdr fastrtps)
  # For plexus/internal/idl_registry.h, included by the embedded IDL text.
  target_include_directories(${target} PRIVATE "${PLEXUS_SDK_INCLUDE_DIR}")
  # Generated code is not ours to fix; keep the project's warnings for our own sources.
  target_compile_options(${target} PRIVATE -w)
endfunction()

function(plexus_add_plugin target)
  cmake_parse_arguments(ARG "" "" "SOURCES;IDL;LIBRARIES" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES})
  set(plexus_target plexus)
  if(NOT TARGET plexus)
    set(plexus_target Plexus::plexus)
  endif()
  target_link_libraries(${target} PRIVATE ${plexus_target} ${ARG_IDL} ${ARG_LIBRARIES})
  set_target_properties(${target} PROPERTIES
    PREFIX "lib"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN OFF
    LIBRARY_OUTPUT_DIRECTORY "${PLEXUS_PLUGIN_OUTPUT_DIR}")
endfunction()
