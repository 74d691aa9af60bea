cmake_minimum_required(VERSION 3.25)
project(tightfit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TIGHTFIT_WERROR "Treat warnings as errors" OFF)
option(TIGHTFIT_BUILD_TESTS "Build the tests" ON)
option(TIGHTFIT_BUILD_BENCH "Build the benchmarks" ON)

find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

set(TIGHTFIT_WARNINGS -Wall -Wextra -Wpedantic)
if(TIGHTFIT_WERROR)
  list(APPEND TIGHTFIT_WARNINGS -Werror)
endif()

# The library: one source file per pipeline stage (scene -> cover -> cell -> lp -> search -> path ->
# validate -> render).  Globbed so that adding a stage does not touch this file.
file(GLOB TIGHTFIT_SOURCES CONFIGURE_DEPENDS src/*.cpp src/detail/*.cpp)
add_library(tightfit_lib STATIC ${TIGHTFIT_SOURCES})
target_include_directories(tightfit_lib PUBLIC include PRIVATE src)
target_link_libraries(tightfit_lib PUBLIC nlohmann_json::nlohmann_json)
target_compile_options(tightfit_lib PRIVATE ${TIGHTFIT_WARNINGS})
set_target_properties(tightfit_lib PROPERTIES OUTPUT_NAME tightfit)

# The OMPL.app importer (`tightfit import omplapp`): a library of its own, so that tightfit_lib does not
# depend on assimp (the mesh reader OMPL.app uses) or Clipper (Debian's libpolyclipping, the exact
# polygon union of the footprints).
find_package(assimp REQUIRED)
find_library(TIGHTFIT_POLYCLIPPING_LIBRARY polyclipping REQUIRED)
find_path(TIGHTFIT_POLYCLIPPING_INCLUDE_DIR polyclipping/clipper.hpp REQUIRED)
file(GLOB TIGHTFIT_IMPORT_SOURCES CONFIGURE_DEPENDS src/import/*.cpp)
add_library(tightfit_import STATIC ${TIGHTFIT_IMPORT_SOURCES})
target_include_directories(tightfit_import PUBLIC include PRIVATE src)
target_include_directories(tightfit_import SYSTEM PRIVATE ${TIGHTFIT_POLYCLIPPING_INCLUDE_DIR})
target_link_libraries(tightfit_import PUBLIC tightfit_lib PRIVATE assimp::assimp ${TIGHTFIT_POLYCLIPPING_LIBRARY})
target_compile_options(tightfit_import PRIVATE ${TIGHTFIT_WARNINGS})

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

add_executable(tightfit app/main.cpp app/command_line.cpp)
target_link_libraries(tightfit PRIVATE tightfit_lib tightfit_import tightfit_raster CLI11::CLI11)
target_compile_options(tightfit PRIVATE ${TIGHTFIT_WARNINGS})
set_target_properties(tightfit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The library example the README quotes; built by default so that it keeps compiling.
add_executable(plan_example examples/plan_example.cpp)
target_link_libraries(plan_example PRIVATE tightfit_lib)
target_compile_options(plan_example PRIVATE ${TIGHTFIT_WARNINGS})
set_target_properties(plan_example PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(TIGHTFIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TIGHTFIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
