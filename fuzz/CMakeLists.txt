# libFuzzer targets for the scene loader, loader + planner, the path file reader and the CLI's
# argument handling.  A separate project, built only with
# clang (Debian's clang-14 + libclang-rt-14-dev provide the fuzzer runtime); scripts/fuzz.sh builds
# and runs it:
#   CXX=clang++-14 cmake -S fuzz -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo && cmake --build build-fuzz
cmake_minimum_required(VERSION 3.25)
project(tightfit_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz/ needs clang (libFuzzer): configure with CXX=clang++-14")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

set(TIGHTFIT_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# The library, instrumented for coverage (fuzzer-no-link) and the sanitizers.
file(GLOB TIGHTFIT_SOURCES CONFIGURE_DEPENDS ${TIGHTFIT_ROOT}/src/*.cpp ${TIGHTFIT_ROOT}/src/detail/*.cpp)
add_library(tightfit_fuzz_lib STATIC ${TIGHTFIT_SOURCES})
target_include_directories(tightfit_fuzz_lib PUBLIC ${TIGHTFIT_ROOT}/include PRIVATE ${TIGHTFIT_ROOT}/src)
target_link_libraries(tightfit_fuzz_lib PUBLIC nlohmann_json::nlohmann_json)
target_compile_options(tightfit_fuzz_lib PUBLIC ${FUZZ_SANITIZERS} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(tightfit_fuzz_lib PUBLIC ${FUZZ_SANITIZERS})

foreach(t fuzz_scene fuzz_plan fuzz_path fuzz_cli)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE tightfit_fuzz_lib)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()

# The CLI's argument handling, instrumented like the library.
target_sources(fuzz_cli PRIVATE ${TIGHTFIT_ROOT}/app/command_line.cpp)
target_include_directories(fuzz_cli PRIVATE ${TIGHTFIT_ROOT}/app)
target_link_libraries(fuzz_cli PRIVATE CLI11::CLI11)
