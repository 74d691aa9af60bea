cmake_minimum_required(VERSION 3.25)
project(tightfit VERSION 0.1.0 LANGUAGES CXX)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TIGHTFIT_WERROR "Treat warnings as errors" OFF)
# Built as a dependency (add_subdirectory, FetchContent), tightfit builds the library and the CLI
# only: no tests, benchmarks or examples, and so needs none of their packages (docs/library.md).
option(TIGHTFIT_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(TIGHTFIT_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(TIGHTFIT_BUILD_EXAMPLES "Build the library examples" ${PROJECT_IS_TOP_LEVEL})
option(TIGHTFIT_INSTALL "Install the library, the headers, the CLI and the CMake and pkg-config packages" ${PROJECT_IS_TOP_LEVEL})

find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

set(TIGHTFIT_WARNINGS -Wall -Wextra -Wpedantic)
if(TIGHTFIT_WERROR)
  list(APPEND TIGHTFIT_WARNINGS -Werror)
endif()

# The library: one source file per pipeline stage (scene -> cover -> cell -> lp -> search -> path ->
# validate -> render).  Globbed so that adding a stage does not touch this file.
file(GLOB TIGHTFIT_SOURCES CONFIGURE_DEPENDS src/*.cpp src/detail/*.cpp)
# Static or shared as BUILD_SHARED_LIBS says; position-independent either way, so that the static
# library links into shared objects (a Python module, a plugin).  The version has one source,
# project(VERSION): the generated header include/tightfit/version.hpp carries it to the code.
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/tightfit/version.hpp @ONLY)
add_library(tightfit_lib ${TIGHTFIT_SOURCES})
add_library(tightfit::tightfit ALIAS tightfit_lib)
target_include_directories(tightfit_lib
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src)
target_link_libraries(tightfit_lib PUBLIC nlohmann_json::nlohmann_json)
target_compile_options(tightfit_lib PRIVATE ${TIGHTFIT_WARNINGS})
set_target_properties(tightfit_lib PROPERTIES OUTPUT_NAME tightfit EXPORT_NAME tightfit POSITION_INDEPENDENT_CODE ON
                                              VERSION ${PROJECT_VERSION}
                                              SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_compile_features(tightfit_lib PUBLIC cxx_std_20)

# The OMPL.app importer (`tightfit import omplapp`): a library of its own, so that tightfit_lib does not
# depend on assimp (the mesh reader OMPL.app uses) or Clipper (Debian's libpolyclipping, the exact
# polygon union of the footprints).
find_package(assimp REQUIRED)
find_library(TIGHTFIT_POLYCLIPPING_LIBRARY polyclipping REQUIRED)
find_path(TIGHTFIT_POLYCLIPPING_INCLUDE_DIR polyclipping/clipper.hpp REQUIRED)
file(GLOB TIGHTFIT_IMPORT_SOURCES CONFIGURE_DEPENDS src/import/*.cpp)
add_library(tightfit_import STATIC ${TIGHTFIT_IMPORT_SOURCES})
set_target_properties(tightfit_import PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(tightfit_import PUBLIC include PRIVATE src)
target_include_directories(tightfit_import SYSTEM PRIVATE ${TIGHTFIT_POLYCLIPPING_INCLUDE_DIR})
target_link_libraries(tightfit_import PUBLIC tightfit_lib PRIVATE assimp::assimp ${TIGHTFIT_POLYCLIPPING_LIBRARY})
target_compile_options(tightfit_import PRIVATE ${TIGHTFIT_WARNINGS})

# tightfit inside OMPL (tightfit::ompl: a state validity checker, a certified motion validator, CellPlanner
# as an ompl::base::Planner): a library of its own, built when OMPL (Debian's libompl-dev) is found, so
# that nothing else depends on OMPL.  OMPL's (and Boost's / Eigen's) headers are SYSTEM includes so that
# their warnings do not trip -Werror.  omplConfig.cmake lists Boost's unversioned libboost_*.so dev links
# (and "ode"), which Debian installs only with the -dev packages; libompl.so records its own dependencies
# (DT_NEEDED), so only the entries that exist as files are linked.
find_package(ompl QUIET)
if(OMPL_FOUND)
  set(TIGHTFIT_OMPL_LIBS "")
  foreach(lib ${OMPL_LIBRARIES})
    if(IS_ABSOLUTE "${lib}" AND EXISTS "${lib}")
      list(APPEND TIGHTFIT_OMPL_LIBS "${lib}")
    endif()
  endforeach()
  file(GLOB TIGHTFIT_OMPL_SOURCES CONFIGURE_DEPENDS src/ompl/*.cpp)
  add_library(tightfit_ompl STATIC ${TIGHTFIT_OMPL_SOURCES})
  add_library(tightfit::ompl ALIAS tightfit_ompl)
  target_include_directories(tightfit_ompl PUBLIC include PRIVATE src)
  target_include_directories(tightfit_ompl SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
  target_link_libraries(tightfit_ompl PUBLIC tightfit_lib ${TIGHTFIT_OMPL_LIBS})
  target_compile_options(tightfit_ompl PRIVATE ${TIGHTFIT_WARNINGS})
  add_executable(ompl_example examples/ompl_example.cpp)
  target_link_libraries(ompl_example PRIVATE tightfit::ompl)
  target_compile_options(ompl_example PRIVATE ${TIGHTFIT_WARNINGS})
  target_compile_definitions(ompl_example PRIVATE TIGHTFIT_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")
  set_target_properties(ompl_example PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
else()
  message(STATUS "OMPL not found: tightfit_ompl, ompl_example and ompl_compare are not built")
endif()

# PNG pictures (`plan --png`): the SVG rasterized by librsvg onto cairo (Debian's librsvg2-dev), a
# library of its own so that tightfit_lib does not depend on them.  librsvg is opened with dlopen
# when a PNG is made (src/raster/rasterize.cpp says why): only its headers are used here.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TIGHTFIT_RSVG REQUIRED IMPORTED_TARGET librsvg-2.0 cairo)
add_library(tightfit_raster STATIC src/raster/rasterize.cpp)
target_include_directories(tightfit_raster PUBLIC include)
target_include_directories(tightfit_raster SYSTEM PRIVATE ${TIGHTFIT_RSVG_INCLUDE_DIRS})
target_link_libraries(tightfit_raster PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(tightfit_raster PRIVATE ${TIGHTFIT_WARNINGS})

add_executable(tightfit app/main.cpp app/command_line.cpp app/batch.cpp)
target_link_libraries(tightfit PRIVATE tightfit_lib tightfit_import tightfit_raster CLI11::CLI11)
target_compile_options(tightfit PRIVATE ${TIGHTFIT_WARNINGS})
set_target_properties(tightfit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The library example the README quotes; built by default so that it keeps compiling.
if(TIGHTFIT_BUILD_EXAMPLES OR TIGHTFIT_BUILD_TESTS)
  add_executable(plan_example examples/plan_example.cpp)
  target_link_libraries(plan_example PRIVATE tightfit_lib)
  target_compile_options(plan_example PRIVATE ${TIGHTFIT_WARNINGS})
  set_target_properties(plan_example PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()

# Installation: the library with its headers and generated version header, the CLI, the CMake
# package (tightfit::tightfit) and tightfit.pc.  tightfit_import is not installed: only the CLI uses
# it, and its dependencies (assimp, Debian's polyclipping, which has no CMake package) would become
# every consumer's (docs/library.md).
if(TIGHTFIT_INSTALL)
  include(cmake/install.cmake)
endif()

if(TIGHTFIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TIGHTFIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The Python module `tightfit` (python/): on by default in a top-level build that finds pybind11 and
# Python 3's headers; the sanitizer presets turn it off (python3 cannot load an instrumented module).
# Debian's python3 (the one with numpy, and the one the tests run) before whatever comes first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
set(TIGHTFIT_PYTHON_DEFAULT OFF)
if(PROJECT_IS_TOP_LEVEL AND Python3_FOUND AND pybind11_FOUND)
  set(TIGHTFIT_PYTHON_DEFAULT ON)
endif()
option(TIGHTFIT_BUILD_PYTHON "Build the Python module (pybind11)" ${TIGHTFIT_PYTHON_DEFAULT})
if(TIGHTFIT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
