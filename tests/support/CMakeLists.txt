# Scene generators shared by the tests and the benches: random tight scenes with a known route
# (stress test, bench/stress.cpp) and large scenes (scale test, bench/scale.cpp).
add_library(tightfit_scene_generators STATIC random_scene.cpp scale_scenes.cpp)
target_include_directories(tightfit_scene_generators PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tightfit_scene_generators PUBLIC tightfit_lib)
target_compile_options(tightfit_scene_generators PRIVATE ${TIGHTFIT_WARNINGS})
