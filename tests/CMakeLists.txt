find_package(GTest REQUIRED)
find_package(Qhull REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
# GMP's exact rationals: the oracle of the exact predicates (tests/property/exact_predicates_test.cpp).
find_library(GMP_LIBRARY gmp REQUIRED)
find_path(GMP_INCLUDE_DIR gmp.h REQUIRED)
# The independent checker needs Debian's python3 with python3-shapely and python3-numpy (installed by
# scripts/install-deps.sh), not whatever python3 comes first on PATH.
find_program(TIGHTFIT_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
include(GoogleTest)
add_subdirectory(support)

# One test program; the folders say what kind of test each file is (unit, property, e2e, cli).
# TIGHTFIT_TEST_GLOB narrows the program to some files while one stage is being worked on.
set(TIGHTFIT_TEST_GLOB "unit/*.cpp;property/*.cpp;e2e/*.cpp;cli/*.cpp" CACHE STRING "test sources")
file(GLOB TIGHTFIT_TEST_SOURCES CONFIGURE_DEPENDS ${TIGHTFIT_TEST_GLOB})
# The tests of tightfit::ompl (e2e/ompl_integration_*.cpp) are a program of their own, built when OMPL is.
list(FILTER TIGHTFIT_TEST_SOURCES EXCLUDE REGEX "e2e/ompl_integration_[^/]*[.]cpp$")
add_executable(tightfit_tests ${TIGHTFIT_TEST_SOURCES})
target_include_directories(tightfit_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${GLPK_INCLUDE_DIR} ${GMP_INCLUDE_DIR})
target_link_libraries(tightfit_tests PRIVATE tightfit_lib tightfit_import tightfit_scene_generators GTest::gtest_main
                      Qhull::qhull_r Qhull::qhullcpp ${GLPK_LIBRARY} ${GMP_LIBRARY})
# The pictures' tests: PNG files rasterized by tightfit_raster and the player's screenshots, decoded
# with cairo (libpng inside), and the player run in Debian's headless chromium.
find_program(TIGHTFIT_CHROMIUM chromium)
target_link_libraries(tightfit_tests PRIVATE tightfit_raster PkgConfig::TIGHTFIT_RSVG)
target_compile_definitions(tightfit_tests PRIVATE TIGHTFIT_CHROMIUM="${TIGHTFIT_CHROMIUM}")
target_compile_options(tightfit_tests PRIVATE ${TIGHTFIT_WARNINGS})
target_compile_definitions(tightfit_tests PRIVATE
  TIGHTFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TIGHTFIT_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes"
  TIGHTFIT_CLI="$<TARGET_FILE:tightfit>"
  TIGHTFIT_PLAN_EXAMPLE="$<TARGET_FILE:plan_example>"
  TIGHTFIT_ORACLE="${PROJECT_SOURCE_DIR}/tests/oracle/validate_path.py"
  TIGHTFIT_PYTHON="${TIGHTFIT_SYSTEM_PYTHON}")
add_dependencies(tightfit_tests tightfit plan_example)
gtest_discover_tests(tightfit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# std::bad_alloc for real: a program of its own because it replaces the global operator new, which in
# tightfit_tests would take new/delete mismatch checking away from every other test under ASan.
add_executable(tightfit_alloc_tests alloc/alloc_failure_test.cpp)
target_link_libraries(tightfit_alloc_tests PRIVATE tightfit_lib GTest::gtest_main)
target_compile_options(tightfit_alloc_tests PRIVATE ${TIGHTFIT_WARNINGS})
target_compile_definitions(tightfit_alloc_tests PRIVATE TIGHTFIT_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")
gtest_discover_tests(tightfit_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# tightfit::ompl inside OMPL: its validity checkers, the planner adapter, ompl::tools::Benchmark.
if(TARGET tightfit_ompl)
  file(GLOB TIGHTFIT_OMPL_TEST_SOURCES CONFIGURE_DEPENDS e2e/ompl_integration_*.cpp)
  add_executable(tightfit_ompl_tests ${TIGHTFIT_OMPL_TEST_SOURCES})
  target_link_libraries(tightfit_ompl_tests PRIVATE tightfit::ompl tightfit_import GTest::gtest_main)
  target_compile_options(tightfit_ompl_tests PRIVATE ${TIGHTFIT_WARNINGS})
  target_compile_definitions(tightfit_ompl_tests PRIVATE TIGHTFIT_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")
  gtest_discover_tests(tightfit_ompl_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()

# ompl_compare --ompl-log read by OMPL's own ompl_benchmark_statistics (Debian's ompl-demos) into Planner
# Arena's database (tests/e2e/ompl_log_test.py).
find_program(TIGHTFIT_OMPL_STATISTICS ompl_benchmark_statistics)
# (bench/ is added after tests/: its targets are known by name here only through TIGHTFIT_BUILD_BENCH.)
if(TIGHTFIT_BUILD_BENCH AND TARGET tightfit_ompl AND TIGHTFIT_OMPL_STATISTICS)
  add_test(NAME OmplLog.BenchmarkLogReadByOmplIntoItsDatabase
           COMMAND ${TIGHTFIT_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/e2e/ompl_log_test.py
                   $<TARGET_FILE:ompl_compare> ${TIGHTFIT_OMPL_STATISTICS})
  set_tests_properties(OmplLog.BenchmarkLogReadByOmplIntoItsDatabase PROPERTIES TIMEOUT 600)
endif()
# Installing and consuming (docs/library.md): an outside project built against the installed prefix
# (find_package, pkg-config) and against the source folder (add_subdirectory, FetchContent).  Each
# runs tests/consumer/run_consumer.cmake in a folder of its own under the build tree.
foreach(mode install subdirectory fetchcontent)
  add_test(NAME Consumer.${mode}
    COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_${mode} -DCXX=${CMAKE_CXX_COMPILER}
            "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
            -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -DSCENE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/queries.json
            -DEXPECT=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
  set_tests_properties(Consumer.${mode} PROPERTIES TIMEOUT 1200)
endforeach()
