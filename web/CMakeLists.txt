# lcnp_web: the civetweb server for remote headless sessions (docs/web-api.md), linked by `lcnp serve`.
find_package(civetweb 1.15 CONFIG REQUIRED)

add_library(lcnp_web STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/api.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/csprng.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gate.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sessions.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/server.cpp)
target_include_directories(lcnp_web PUBLIC ${LCNP_SOURCE_DIR})
target_link_libraries(lcnp_web PUBLIC lcnp_core lcnp_view civetweb::civetweb-cpp)
# The browser client is served from the source tree unless `lcnp serve --static DIR` says otherwise.
target_compile_definitions(lcnp_web PRIVATE LCNP_WEB_STATIC_DIR="${CMAKE_CURRENT_SOURCE_DIR}/static")

# `lcnp serve` is compiled only when this library exists (the CLI builds without it). app/ is added
# before web/, so the link is made here (a later directory may link an earlier one's target).
if(TARGET lcnp)
  target_link_libraries(lcnp PRIVATE lcnp_web)
  target_compile_definitions(lcnp PRIVATE LCNP_HAVE_WEB)
endif()
