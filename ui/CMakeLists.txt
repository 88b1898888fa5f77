# lcnp-studio: the desktop GUI (Dear ImGui 1.86 + GLFW + OpenGL 3.3 core, all from Debian).
# ImGui has no CMake config; imgui.pc gives the static library with the GLFW and OpenGL 3 backends.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET GLOBAL imgui)
find_package(glfw3 3.3 REQUIRED)
find_package(OpenGL REQUIRED)

file(GLOB LCNP_STUDIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(lcnp-studio ${LCNP_STUDIO_SOURCES})
target_include_directories(lcnp-studio PRIVATE ${LCNP_SOURCE_DIR})
# stb_image_write is compiled into libstb: no STB_IMAGE_WRITE_IMPLEMENTATION here.
target_link_libraries(lcnp-studio PRIVATE lcnp_view lcnp_session lcnp_plan lcnp_scene lcnp_util
  PkgConfig::IMGUI glfw OpenGL::GL stb Threads::Threads)
