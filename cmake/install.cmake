# Installation of the library, the CLI and the packages that find them (included by CMakeLists.txt
# when TIGHTFIT_INSTALL is on).
include(CMakePackageConfigHelpers)

set(TIGHTFIT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tightfit)

install(TARGETS tightfit_lib EXPORT tightfitTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# With a shared library the installed CLI finds it relative to itself, wherever the prefix is.
set_target_properties(tightfit PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS tightfit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# import_omplapp.hpp declares tightfit_import, which is not installed.
install(DIRECTORY include/tightfit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp" PATTERN "import_omplapp.hpp" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/include/tightfit/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tightfit)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})

install(EXPORT tightfitTargets NAMESPACE tightfit:: DESTINATION ${TIGHTFIT_CMAKE_DIR})
configure_package_config_file(cmake/tightfitConfig.cmake.in ${PROJECT_BINARY_DIR}/tightfitConfig.cmake
  INSTALL_DESTINATION ${TIGHTFIT_CMAKE_DIR})
# 0.x: a minor version may break the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tightfitConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/tightfitConfig.cmake ${PROJECT_BINARY_DIR}/tightfitConfigVersion.cmake
  DESTINATION ${TIGHTFIT_CMAKE_DIR})

# pkg-config: the include and lib folders relative to the prefix, so that the prefix can move.
file(RELATIVE_PATH TIGHTFIT_PC_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
file(RELATIVE_PATH TIGHTFIT_PC_INCLUDEDIR ${CMAKE_INSTALL_PREFIX} ${CMAKE_INSTALL_FULL_INCLUDEDIR})
file(RELATIVE_PATH TIGHTFIT_PC_LIBDIR ${CMAKE_INSTALL_PREFIX} ${CMAKE_INSTALL_FULL_LIBDIR})
configure_file(cmake/tightfit.pc.in ${PROJECT_BINARY_DIR}/tightfit.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/tightfit.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
