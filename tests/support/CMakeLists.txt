# Random tight scenes with a known route, shared by the stress test and bench/stress.cpp.
add_library(tightfit_random_scene STATIC random_scene.cpp)
target_include_directories(tightfit_random_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tightfit_random_scene PUBLIC tightfit_lib)
target_compile_options(tightfit_random_scene PRIVATE ${TIGHTFIT_WARNINGS})
