# The `lcnp` Python module (pybind11 from Debian; docs/python.md). Links the core statically, so the
# one .so is all an installed copy needs; it finds the assets from its own location.
pybind11_add_module(lcnp_python MODULE module.cpp py_errors.cpp py_json.cpp py_push.cpp py_session.cpp py_batch.cpp)
set_target_properties(lcnp_python PROPERTIES OUTPUT_NAME lcnp LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_include_directories(lcnp_python PRIVATE ${LCNP_SOURCE_DIR})
target_link_libraries(lcnp_python PRIVATE lcnp_core lcnp_experiment)
target_compile_definitions(lcnp_python PRIVATE LCNP_VERSION="${PROJECT_VERSION}")

# Where `cmake --install` puts it: Debian's python3 reads /usr/lib/python3/dist-packages (and
# /usr/local/lib/python3.X/dist-packages); PYTHONPATH=P/lib/python3/dist-packages for another prefix.
set(LCNP_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING "Install folder of the lcnp module, under the prefix")
install(TARGETS lcnp_python LIBRARY DESTINATION ${LCNP_PYTHON_INSTALL_DIR})

# pytest suite (python/tests, Debian's python3-pytest) through ctest, against the built module and CLI.
if(LCNP_BUILD_TESTS)
  enable_testing()  # this folder comes before tests/, where the top level enables testing
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE lcnp_no_pytest
                  OUTPUT_QUIET ERROR_QUIET)
  if(lcnp_no_pytest EQUAL 0)
    get_filename_component(lcnp_shared_default "${LCNP_SOURCE_DIR}/../shared" ABSOLUTE)
    if(LCNP_SHARED_DIR)  # tests/CMakeLists.txt's cache entry, once it exists
      set(lcnp_shared_default "${LCNP_SHARED_DIR}")
    endif()
    add_test(NAME python.pytest
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python.pytest PROPERTIES TIMEOUT 600
      ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python;LCNP_ASSETS=${LCNP_SOURCE_DIR}/assets;LCNP_CLI=$<TARGET_FILE:lcnp>;LCNP_SHARED_DIR=${lcnp_shared_default}")
  else()
    message(STATUS "python.pytest skipped: ${Python3_EXECUTABLE} lacks pytest or numpy (python3-pytest, python3-numpy)")
  endif()
endif()

# The binding's cost: bench/python_push.py (10,000 simulate_push calls from Python against bench_push).
if(LCNP_BUILD_TESTS AND LCNP_BUILD_BENCH)  # bench/ comes later: the target is named, not tested
  add_test(NAME bench.python_push
    COMMAND ${Python3_EXECUTABLE} ${LCNP_SOURCE_DIR}/bench/python_push.py $<TARGET_FILE:bench_push> --runs 5 --check)
  set_tests_properties(bench.python_push PROPERTIES TIMEOUT 300 ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()
