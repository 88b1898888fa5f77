# lcnp: the CLI. Subcommands are cmd_*.cpp files in app/lcnp/ and register themselves.
file(GLOB LCNP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lcnp/*.cpp)
add_executable(lcnp ${LCNP_CLI_SOURCES})
target_include_directories(lcnp PRIVATE ${LCNP_SOURCE_DIR})
target_link_libraries(lcnp PRIVATE lcnp_core)
