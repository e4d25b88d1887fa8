# cmake -DSCENARIO=example|new_plugin -DPLEXUS_BUILD_DIR=<build> -DPLEXUS_SOURCE_DIR=<source>
#       -DCTEST_COMMAND=<ctest> -P sdk_install_test.cmake
#
# Installs the build tree to a fresh temporary prefix with `cmake --install`, then works from that
# prefix only, as a user outside the Plexus tree would:
#   example     checks that only the public headers were installed, that the bash completion
#               was, and that `plexus plugins` sees the prefix's plugins only; builds
#               examples/out_of_tree_plugin (an IDL type of its own) against the prefix and runs
#               its graph with the installed host.
#   new_plugin  runs the installed `plexus new plugin`, builds the folder as it was written and
#               runs its ctest: the unit test, and its graph run by the installed host.
# The temporary directory is unique to this run and removed at the end, pass or fail.
cmake_minimum_required(VERSION 3.25)

# ---- A directory of our own ----
if(DEFINED ENV{TMPDIR})
  set(temp_root "$ENV{TMPDIR}")
else()
  set(temp_root "/tmp")
endif()
string(TIMESTAMP now "%s")
set(seed "${now}")
while(TRUE)
  string(RANDOM LENGTH 12 ALPHABET "abcdefghijklmnopqrstuvwxyz0123456789" RANDOM_SEED "${seed}"
         suffix)
  set(work "${temp_root}/plexus_sdk_${SCENARIO}_${suffix}")
  if(NOT EXISTS "${work}")
    break()
  endif()
  math(EXPR seed "${seed} + 1")
endwhile()
file(MAKE_DIRECTORY "${work}")
set(prefix "${work}/prefix")

function(fail message)
  file(REMOVE_RECURSE "${work}")
  message(FATAL_ERROR "${message}")
endfunction()

# run(<what> <output variable> COMMAND ... [WORKING_DIRECTORY dir]): runs a command, fails the test
# with its output unless it exits 0, and returns stdout and stderr together.
function(run what output_variable)
  cmake_parse_arguments(ARG "" "WORKING_DIRECTORY" "COMMAND" ${ARGN})
  if(NOT ARG_WORKING_DIRECTORY)
    set(ARG_WORKING_DIRECTORY "${work}")
  endif()
  execute_process(COMMAND ${ARG_COMMAND}
    WORKING_DIRECTORY "${ARG_WORKING_DIRECTORY}"
    RESULT_VARIABLE exit_code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT exit_code EQUAL 0)
    string(REPLACE ";" " " command_line "${ARG_COMMAND}")
    fail("${what} failed (${exit_code}): ${command_line}\n${out}${err}")
  endif()
  message(STATUS "${what}: ok")
  set(${output_variable} "${out}${err}" PARENT_SCOPE)
endfunction()

function(expect_match what regex text)
  if(NOT text MATCHES "${regex}")
    fail("${what}: expected to match \"${regex}\", got:\n${text}")
  endif()
endfunction()

# Configures and builds the project in `source` in `binary` against the prefix, and nothing else:
# no package registry, and Plexus_DIR must come out inside the prefix.
function(build_against_prefix what source binary)
  run("configure ${what}" ignored COMMAND "${CMAKE_COMMAND}" -S "${source}" -B "${binary}"
      "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
  file(STRINGS "${binary}/CMakeCache.txt" plexus_dir REGEX "^Plexus_DIR:")
  if(NOT plexus_dir STREQUAL "Plexus_DIR:PATH=${prefix}/lib/cmake/Plexus")
    fail("${what} found the SDK outside the prefix: ${plexus_dir}")
  endif()
  run("build ${what}" ignored COMMAND "${CMAKE_COMMAND}" --build "${binary}" -j2)
endfunction()

run("cmake --install" ignored
    COMMAND "${CMAKE_COMMAND}" --install "${PLEXUS_BUILD_DIR}" --prefix "${prefix}")
set(plexus "${prefix}/bin/plexus")

if(SCENARIO STREQUAL "example")
  # Exactly the public headers: core/include/plexus and the IDL types' headers, nothing else.
  file(GLOB_RECURSE installed RELATIVE "${prefix}/include" "${prefix}/include/*")
  file(GLOB_RECURSE expected RELATIVE "${PLEXUS_SOURCE_DIR}/core/include"
       "${PLEXUS_SOURCE_DIR}/core/include/*.h")
  file(GLOB idl_files "${PLEXUS_SOURCE_DIR}/idl/*.idl")
  foreach(idl IN LISTS idl_files)
    get_filename_component(stem "${idl}" NAME_WE)
    list(APPEND expected "plexus/msg/${stem}.h")
  endforeach()
  list(SORT installed)
  list(SORT expected)
  if(NOT installed STREQUAL expected)
    fail("installed headers differ from the public ones:\n  installed: ${installed}\n  public: ${expected}")
  endif()
  list(LENGTH installed header_count)
  message(STATUS "installed headers: exactly the ${header_count} public ones")

  # Bash completion where bash-completion loads it on demand, the script of this tree.
  set(completion "${prefix}/share/bash-completion/completions/plexus")
  if(NOT EXISTS "${completion}")
    fail("cmake --install did not install the bash completion at ${completion}")
  endif()
  file(SHA256 "${completion}" installed_completion)
  file(SHA256 "${PLEXUS_SOURCE_DIR}/core/src/cli/plexus-completion.bash" source_completion)
  if(NOT installed_completion STREQUAL source_completion)
    fail("${completion} differs from core/src/cli/plexus-completion.bash")
  endif()
  message(STATUS "bash completion: installed at share/bash-completion/completions/plexus")

  # The installed host loads the prefix's plugins and no others: the build tree's would add
  # plugins (bench) or be refused as duplicates.
  run("plexus plugins" listing
      COMMAND "${CMAKE_COMMAND}" -E env --unset=PLEXUS_PLUGIN_PATH "${plexus}" plugins)
  foreach(type CsvRecorder Delay FirstOrderPlant Gain Pid SignalSource)
    expect_match("plexus plugins" "std/${type} " "${listing}")
  endforeach()
  file(GLOB installed_plugins "${prefix}/lib/plexus/plugins/*.so")
  # The templates this suite builds in tree (tests/sdk/CMakeLists.txt) are not part of the SDK.
  if(EXISTS "${prefix}/lib/plexus/plugins/libsdk_rendered_plugin.so")
    fail("cmake --install installed the test suite's sdk_rendered_plugin")
  endif()
  list(LENGTH installed_plugins installed_plugin_count)
  expect_match("plexus plugins" " component types in ${installed_plugin_count} plugins\n"
               "${listing}")
  if(listing MATCHES "refused")
    fail("plexus plugins refused files:\n${listing}")
  endif()
  run("plexus plugins std/Gain" gain COMMAND "${plexus}" plugins std/Gain)
  expect_match("plexus plugins std/Gain" "Filename +${prefix}/lib/plexus/plugins/libplexus_std.so"
               "${gain}")

  set(example_build "${work}/example")
  build_against_prefix("examples/out_of_tree_plugin"
                       "${PLEXUS_SOURCE_DIR}/examples/out_of_tree_plugin" "${example_build}")
  set(with_example "PLEXUS_PLUGIN_PATH=${example_build}/plugins")
  run("plexus plugins example/ThermalMass" description
      COMMAND "${CMAKE_COMMAND}" -E env "${with_example}" "${plexus}" plugins example/ThermalMass)
  expect_match("plexus plugins example/ThermalMass" "example::msg::Temperature" "${description}")
  file(MAKE_DIRECTORY "${work}/run")
  run("plexus run the example graph" summary WORKING_DIRECTORY "${work}/run"
      COMMAND "${CMAKE_COMMAND}" -E env "${with_example}" "${plexus}" run
              "${PLEXUS_SOURCE_DIR}/examples/out_of_tree_plugin/graph.xml"
              --sim --duration 3 --no-dds --output-dir "${work}/run")
  # 10 Hz for 3 s of simulated time, and still active at the end.
  expect_match("the example run" "body +example/ThermalMass +30 [^\n]* active" "${summary}")
  # The recorder found the plugin's own type's fields (from its embedded IDL), and the heater
  # switched on at 1 s warmed the body above the ambient 21.5 degC.
  file(STRINGS "${work}/run/body_temperature.csv" rows)
  list(GET rows 0 columns)
  list(GET rows -1 last_row)
  if(NOT columns STREQUAL "receive_time_ns,header.stamp_ns,header.seq,celsius")
    fail("body_temperature.csv has the columns \"${columns}\"")
  endif()
  string(REGEX REPLACE ".*," "" last_celsius "${last_row}")
  if(NOT last_celsius GREATER 21.6)
    fail("the body did not warm up: last row \"${last_row}\"")
  endif()
  message(STATUS "example: ThermalMass stepped 30 times, ended at ${last_celsius} degC")

elseif(SCENARIO STREQUAL "new_plugin")
  run("plexus new plugin" ignored
      COMMAND "${plexus}" new plugin sdk_fresh_plugin --component FreshFilter --output-dir "${work}")
  set(plugin_build "${work}/sdk_fresh_plugin/build")
  build_against_prefix("the new plugin" "${work}/sdk_fresh_plugin" "${plugin_build}")
  # The graph test must be run by the installed host, not by a build tree's.
  file(READ "${plugin_build}/CTestTestfile.cmake" test_file)
  expect_match("the graph test's host" "${prefix}/bin/plexus" "${test_file}")
  run("ctest of the new plugin" results
      COMMAND "${CTEST_COMMAND}" --test-dir "${plugin_build}" --output-on-failure)
  expect_match("ctest of the new plugin" "100% tests passed, 0 tests failed out of 7" "${results}")
  expect_match("ctest of the new plugin" "sdk_fresh_plugin\\.graph [.]+ +Passed" "${results}")
else()
  fail("SCENARIO must be example or new_plugin, not \"${SCENARIO}\"")
endif()

file(REMOVE_RECURSE "${work}")
