# Benchmark programs print tables; they are never run as tests.
file(GLOB TIGHTFIT_BENCH_SOURCES CONFIGURE_DEPENDS *.cpp)
foreach(src ${TIGHTFIT_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE tightfit_lib)
  target_compile_options(${name} PRIVATE ${TIGHTFIT_WARNINGS})
  target_compile_definitions(${name} PRIVATE TIGHTFIT_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()

# bench_polytope is a Google Benchmark program and times GLPK beside the hand-written LP solver.
# Without Google Benchmark or GLPK it is left out of the default build.
find_package(benchmark QUIET)
find_library(TIGHTFIT_GLPK_LIBRARY glpk)
find_path(TIGHTFIT_GLPK_INCLUDE_DIR glpk.h)
if(benchmark_FOUND AND TIGHTFIT_GLPK_LIBRARY AND TIGHTFIT_GLPK_INCLUDE_DIR)
  target_include_directories(bench_polytope PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${TIGHTFIT_GLPK_INCLUDE_DIR})
  target_link_libraries(bench_polytope PRIVATE benchmark::benchmark ${TIGHTFIT_GLPK_LIBRARY})
else()
  message(STATUS "Google Benchmark or GLPK not found: bench_polytope is not built by default")
  set_target_properties(bench_polytope PROPERTIES EXCLUDE_FROM_ALL TRUE)
endif()

# red_team re-checks solved paths with the independent checker (--oracle-every).
target_compile_definitions(red_team PRIVATE TIGHTFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# stress and scale plan generated scenes from tests/support (shared with the stress and scale tests).
if(NOT TARGET tightfit_scene_generators)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/support ${CMAKE_BINARY_DIR}/tests/support)
endif()
target_link_libraries(scale PRIVATE tightfit_scene_generators)
target_link_libraries(table1 PRIVATE tightfit_scene_generators)  # turned_scene.hpp
target_link_libraries(validate_cost PRIVATE tightfit_import)  # OMPL.app's problems
target_link_libraries(queries PRIVATE tightfit_scene_generators)  # random_queries.hpp
if(TARGET stress)
  target_link_libraries(stress PRIVATE tightfit_scene_generators)
  target_compile_definitions(stress PRIVATE
    TIGHTFIT_ORACLE="${PROJECT_SOURCE_DIR}/tests/oracle/validate_path.py")
endif()

# ompl_compare compares tightfit with OMPL's planners: only this bench links OMPL, through tightfit::ompl
# (found at the top level).  Without OMPL the target is left out of the default build.
if(TARGET ompl_compare)
  if(TARGET tightfit_ompl)
    target_link_libraries(ompl_compare PRIVATE tightfit::ompl tightfit_import)
  else()
    set_target_properties(ompl_compare PROPERTIES EXCLUDE_FROM_ALL TRUE)
  endif()
endif()
