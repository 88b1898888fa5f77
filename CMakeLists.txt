cmake_minimum_required(VERSION 3.22)
project(lcnp_studio VERSION 0.1.0 LANGUAGES CXX)

# One build. The core library needs no GUI or HTTP dependency; the GUI and web parts are options.
option(LCNP_BUILD_GUI   "Build lcnp-studio (Dear ImGui + GLFW + OpenGL)" ON)
option(LCNP_BUILD_WEB   "Build the civetweb server" ON)
option(LCNP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(LCNP_BUILD_BENCH "Build the benchmarks against peers (CGAL, OMPL, OpenCV)" ON)
option(LCNP_WITH_CGAL   "Build the CGAL oracle tests and benchmarks" ON)
# `lcnp bench tasks` under mpirun splits its runs across ranks (OpenMPI from Debian); on when found.
include(CheckLanguage)
check_language(C)
if(CMAKE_C_COMPILER)
  enable_language(C)  # FindMPI's C component needs the C language
  find_package(MPI COMPONENTS C QUIET)
endif()
option(LCNP_WITH_MPI    "Build lcnp with MPI support for batch runs across machines" ${MPI_C_FOUND})
if(LCNP_WITH_MPI AND NOT MPI_C_FOUND)
  message(WARNING "LCNP_WITH_MPI is ON but no MPI was found: building without MPI")
  set(LCNP_WITH_MPI OFF)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Drop shared libraries nothing uses (OpenCV's CMake config names many): faster process start.
add_link_options(-Wl,--as-needed)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(nanoflann 1.4 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
find_package(Threads REQUIRED)
# OMPL 1.5 (optional): the car planner's Reeds–Shepp words, and the peer of bench_plan / bench_car and
# the car oracle test. libompl.so carries its own dependencies; Debian lacks some of the listed dev
# symlinks (libboost_filesystem.so), so only libraries that exist are linked; /usr/include is left
# out of the include dirs (as a per-source include dir it would break #include_next).
find_package(ompl QUIET)
set(LCNP_OMPL_LIBS "")
set(LCNP_OMPL_INCLUDE_DIRS "")
if(ompl_FOUND)
  foreach(_l ${OMPL_LIBRARIES})
    if(EXISTS "${_l}")
      list(APPEND LCNP_OMPL_LIBS "${_l}")
    endif()
  endforeach()
  set(LCNP_OMPL_INCLUDE_DIRS ${OMPL_INCLUDE_DIRS})
  list(REMOVE_ITEM LCNP_OMPL_INCLUDE_DIRS /usr/include)
endif()

set(LCNP_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
# Where executables find assets/ at run time when not given a path.
add_compile_definitions(LCNP_ASSET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/assets")

add_subdirectory(core)
add_subdirectory(app)
if(LCNP_BUILD_GUI)
  add_subdirectory(ui)
endif()
if(LCNP_BUILD_WEB)
  add_subdirectory(web)
endif()
if(LCNP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LCNP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
