# `cmake --install build --prefix P`: the programs, their data, the docs, man pages, a .desktop file
# and an icon; and CPack's Debian package of the same files (docs/ARCHITECTURE.md, "Install layout").
# The programs find P/share/lcnp from their own location (core/util/install_dirs.h).
include(GNUInstallDirs)
# Installing (and so cpack) takes the programs as built and does not first build every test and
# benchmark target ("all"): the package test then costs seconds.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

set(LCNP_DATA_DIR ${CMAKE_INSTALL_DATADIR}/lcnp)
set(LCNP_DOC_DIR ${CMAKE_INSTALL_DATADIR}/doc/lcnp-studio)

foreach(t lcnp lcnp-rig lcnp-studio)
  if(TARGET ${t})
    install(TARGETS ${t} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()

install(DIRECTORY ${LCNP_SOURCE_DIR}/assets/ DESTINATION ${LCNP_DATA_DIR}/assets)
if(TARGET lcnp_web)
  install(DIRECTORY ${LCNP_SOURCE_DIR}/web/static/ DESTINATION ${LCNP_DATA_DIR}/web)
endif()
install(FILES ${LCNP_SOURCE_DIR}/README.md DESTINATION ${LCNP_DOC_DIR})
install(DIRECTORY ${LCNP_SOURCE_DIR}/docs/ DESTINATION ${LCNP_DOC_DIR})
if(TARGET lcnp-studio)
  install(FILES ${CMAKE_CURRENT_LIST_DIR}/lcnp-studio.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES ${CMAKE_CURRENT_LIST_DIR}/lcnp-studio.svg
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
endif()

# Man pages from each program's --help (help2man); `lcnp`'s page lists every command's usage too.
find_program(LCNP_HELP2MAN help2man)
if(LCNP_HELP2MAN)
  set(man_dir ${CMAKE_BINARY_DIR}/man)
  set(man_pages "")
  set(lcnp_man_lcnp "LCNP Studio command line (Local Control around a Nominal Path)")
  set(lcnp_man_lcnp-studio "LCNP Studio desktop workbench for task-level pushing strategies")
  set(lcnp_man_lcnp-rig "virtual Puma rig speaking the LCNP rig protocol")
  foreach(t lcnp lcnp-rig lcnp-studio)
    if(NOT TARGET ${t})
      continue()
    endif()
    set(include_arg "")
    set(deps ${t})
    if(t STREQUAL "lcnp")
      set(include_arg --include=${man_dir}/lcnp-commands.h2m)
      add_custom_command(OUTPUT ${man_dir}/lcnp-commands.h2m
        COMMAND ${CMAKE_COMMAND} -E make_directory ${man_dir}
        COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/man-commands.sh $<TARGET_FILE:lcnp> > ${man_dir}/lcnp-commands.h2m
        DEPENDS lcnp ${CMAKE_CURRENT_LIST_DIR}/man-commands.sh VERBATIM)
      list(APPEND deps ${man_dir}/lcnp-commands.h2m)
    endif()
    add_custom_command(OUTPUT ${man_dir}/${t}.1
      COMMAND ${CMAKE_COMMAND} -E make_directory ${man_dir}
      COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
              ${LCNP_HELP2MAN} --no-info --no-discard-stderr --section=1
              --version-string=${PROJECT_VERSION} --name=${lcnp_man_${t}} ${include_arg}
              --output=${man_dir}/${t}.1 $<TARGET_FILE:${t}>
      DEPENDS ${deps} VERBATIM)
    list(APPEND man_pages ${man_dir}/${t}.1)
  endforeach()
  add_custom_target(man ALL DEPENDS ${man_pages})
  install(FILES ${man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "man pages skipped: help2man not found")
endif()

# ---- the Debian package: `cpack -G DEB` in the build folder → lcnp-studio_<version>_<arch>.deb ----
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME lcnp-studio)
set(CPACK_PACKAGE_VENDOR "LCNP Studio")
set(CPACK_PACKAGE_CONTACT "LCNP Studio maintainers <lcnp-studio@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Workbench for task-level robot pushing strategies (LCNP)")
set(CPACK_PACKAGE_DESCRIPTION
    "LCNP Studio plans a nominal path for a pushed polygon in its 2+1D configuration space and runs\n\
local feedback controllers around it (Local Control around a Nominal Path). It has a command line\n\
(lcnp), a desktop studio (lcnp-studio), a web client (lcnp serve), a virtual rig (lcnp-rig) and a\n\
Python module (lcnp).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://localhost/lcnp-studio")
# The runtime libraries' packages come from dpkg-shlibdeps (never the -dev packages); the Python
# module needs the interpreter it was built for, and NumPy to view the C-space grid as an array.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
if(TARGET lcnp_python)
  math(EXPR LCNP_PY_NEXT_MINOR "${Python3_VERSION_MINOR} + 1")
  set(CPACK_DEBIAN_PACKAGE_DEPENDS
      "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), python3 (<< ${Python3_VERSION_MAJOR}.${LCNP_PY_NEXT_MINOR})")
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-numpy, xdg-utils")
  set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-matplotlib")
endif()
include(CPack)

# The install tests (tests/install/): a staged install run from elsewhere, and the package's contents.
if(LCNP_BUILD_TESTS)
  add_test(NAME install.staged
    COMMAND sh ${LCNP_SOURCE_DIR}/tests/install/staged.sh ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/tests/install-staged)
  set_tests_properties(install.staged PROPERTIES TIMEOUT 300)
  add_test(NAME install.deb
    COMMAND sh ${LCNP_SOURCE_DIR}/tests/install/deb.sh ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/tests/install-deb)
  set_tests_properties(install.deb PROPERTIES TIMEOUT 300)
endif()
