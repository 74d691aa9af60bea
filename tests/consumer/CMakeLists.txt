# An outside project that uses tightfit, as a user's would (tests/consumer/run_consumer.cmake drives
# it).  TIGHTFIT_CONSUME says how it gets tightfit:
#   package       find_package(tightfit) from an installed prefix (CMAKE_PREFIX_PATH)
#   subdirectory  add_subdirectory(TIGHTFIT_SOURCE_DIR)
#   fetchcontent  FetchContent from the local source folder TIGHTFIT_SOURCE_DIR
cmake_minimum_required(VERSION 3.25)
project(tightfit_consumer LANGUAGES CXX)

set(TIGHTFIT_CONSUME "package" CACHE STRING "package, subdirectory or fetchcontent")
if(TIGHTFIT_CONSUME STREQUAL "package")
  find_package(tightfit 0.1 REQUIRED)
elseif(TIGHTFIT_CONSUME STREQUAL "subdirectory")
  add_subdirectory(${TIGHTFIT_SOURCE_DIR} tightfit)
elseif(TIGHTFIT_CONSUME STREQUAL "fetchcontent")
  include(FetchContent)
  FetchContent_Declare(tightfit SOURCE_DIR ${TIGHTFIT_SOURCE_DIR})
  FetchContent_MakeAvailable(tightfit)
else()
  message(FATAL_ERROR "TIGHTFIT_CONSUME: unknown way \"${TIGHTFIT_CONSUME}\"")
endif()

# As a dependency tightfit builds no tests, benchmarks or examples.
if(NOT TIGHTFIT_CONSUME STREQUAL "package")
  foreach(target tightfit_tests tightfit_alloc_tests table1 queries plan_example)
    if(TARGET ${target})
      message(FATAL_ERROR "tightfit as a dependency defines the target ${target}")
    endif()
  endforeach()
endif()

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE tightfit::tightfit)
