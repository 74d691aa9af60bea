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
