# libFuzzer targets for every reader of outside input (issue 20): scene and car scene JSON, run logs,
# support files, push records, HTTP requests and WebSocket messages into the API, rig protocol lines,
# recognizer model files. Built with Debian's clang in a separate small project (tests/fuzz/project)
# into build/fuzz, linking this build's static libraries; ctest runs each for a bounded count
# (fuzz.<target>, LCNP_FUZZ_RUNS inputs over its seed corpus tests/fuzz/corpus/<target>);
# scripts/fuzz.sh runs them longer and writes the table of docs/reliability.md.
set(LCNP_FUZZ_CXX /usr/bin/clang++ CACHE FILEPATH "clang++ with libFuzzer, for the fuzz targets")
set(LCNP_FUZZ_RUNS 10000 CACHE STRING "Inputs each fuzz target runs in ctest")
option(LCNP_FUZZ "Build the libFuzzer targets and run each for a bounded count in ctest" ON)

execute_process(COMMAND ${LCNP_FUZZ_CXX} -print-file-name=libclang_rt.fuzzer-x86_64.a
  OUTPUT_VARIABLE fuzz_rt OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT LCNP_FUZZ OR NOT EXISTS "${LCNP_FUZZ_CXX}" OR NOT EXISTS "${fuzz_rt}")
  message(STATUS "fuzz targets skipped: no ${LCNP_FUZZ_CXX} with libFuzzer (apt-get install clang)")
  return()
endif()

set(fuzz_targets scene car_scene runlog support push_record rig_line api ws model)
set(fuzz_libs lcnp_web lcnp_experiment lcnp_session lcnp_render lcnp_view lcnp_robot lcnp_arm lcnp_vision lcnp_car lcnp_point
  lcnp_exec lcnp_control lcnp_plan lcnp_push lcnp_cspace lcnp_scene lcnp_geom lcnp_util)
set(fuzz_archives "")
foreach(l ${fuzz_libs})
  list(APPEND fuzz_archives $<TARGET_FILE:${l}>)
endforeach()
# Lists cross into the sub-project with | between items (LIST_SEPARATOR).
list(JOIN fuzz_archives "|" fuzz_archives_arg)
list(JOIN LCNP_OMPL_LIBS "|" fuzz_extra_arg)
include(ExternalProject)
set(LCNP_FUZZ_DIR ${CMAKE_BINARY_DIR}/fuzz)
ExternalProject_Add(lcnp_fuzz
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/project
  BINARY_DIR ${LCNP_FUZZ_DIR}
  LIST_SEPARATOR |
  CMAKE_ARGS -DCMAKE_CXX_COMPILER=${LCNP_FUZZ_CXX} -DCMAKE_BUILD_TYPE=Release -DLCNP_SOURCE_DIR=${LCNP_SOURCE_DIR}
    "-DLCNP_ARCHIVES=${fuzz_archives_arg}" "-DLCNP_EXTRA_LIBS=${fuzz_extra_arg}"
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  DEPENDS ${fuzz_libs})

foreach(t ${fuzz_targets})
  add_test(NAME fuzz.${t} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_target.sh ${LCNP_FUZZ_DIR}/fuzz_${t}
    ${CMAKE_CURRENT_SOURCE_DIR} ${t} ${LCNP_FUZZ_RUNS} ${CMAKE_CURRENT_BINARY_DIR}/work/${t})
  set_tests_properties(fuzz.${t} PROPERTIES TIMEOUT 300 LABELS fuzz ENVIRONMENT "${LCNP_TEST_ENV}")
endforeach()
