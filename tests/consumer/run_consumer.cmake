# The consumer test (cmake -P): builds and runs tests/consumer against tightfit one way (MODE).
#   MODE=install       cmake --install BUILD_DIR into WORK_DIR/prefix, then the consumer with
#                      find_package and, compiled by hand, with pkg-config
#   MODE=subdirectory  the consumer with add_subdirectory(SOURCE_DIR), built and run
#   MODE=fetchcontent  the consumer with FetchContent(SOURCE_DIR), configured only (the build is the
#                      subdirectory one's)
# As a dependency, tightfit must need no test-only package: the consumer is configured with those
# disabled (CMAKE_DISABLE_FIND_PACKAGE_*), so a find_package of one fails the test.
# Other variables: WORK_DIR (emptied first), CXX, CXX_FLAGS, LINKER_FLAGS, LAUNCHER, SCENE, EXPECT.
cmake_minimum_required(VERSION 3.25)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(JOIN " " cmd ${ARGN})
    message(FATAL_ERROR "failed (${rc}): ${cmd}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

function(expect_output what)
  if(NOT run_output MATCHES "^tightfit ${EXPECT}\n(solved [0-9]+ poses valid\n)+$")
    message(FATAL_ERROR "${what}: unexpected output:\n${run_output}")
  endif()
  message(STATUS "${what}: ${run_output}")
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(consumer_src ${CMAKE_CURRENT_LIST_DIR})
set(common -DCMAKE_CXX_COMPILER=${CXX} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
if(LAUNCHER)
  list(APPEND common -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
set(no_test_packages -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_DISABLE_FIND_PACKAGE_Qhull=ON
                     -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON -DCMAKE_DISABLE_FIND_PACKAGE_ompl=ON)

if(MODE STREQUAL "install")
  set(prefix ${WORK_DIR}/prefix)
  run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
  foreach(f include/tightfit/environment.hpp include/tightfit/version.hpp lib/cmake/tightfit/tightfitConfig.cmake
            lib/cmake/tightfit/tightfitConfigVersion.cmake lib/pkgconfig/tightfit.pc bin/tightfit share/doc/tightfit/LICENSE)
    if(NOT EXISTS ${prefix}/${f})
      message(FATAL_ERROR "not installed: ${f}")
    endif()
  endforeach()
  if(EXISTS ${prefix}/include/tightfit/import_omplapp.hpp)
    message(FATAL_ERROR "import_omplapp.hpp installed without its library")
  endif()
  run(${prefix}/bin/tightfit --version)
  if(NOT run_output STREQUAL "tightfit ${EXPECT}\n")
    message(FATAL_ERROR "installed CLI: --version says \"${run_output}\"")
  endif()
  # find_package
  run(${CMAKE_COMMAND} -S ${consumer_src} -B ${WORK_DIR}/package -DTIGHTFIT_CONSUME=package
      -DCMAKE_PREFIX_PATH=${prefix} ${common})
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/package)
  run(${WORK_DIR}/package/consumer ${SCENE})
  expect_output("find_package")
  # pkg-config, with the compiler by hand as a Makefile would
  find_program(PKG_CONFIG pkg-config REQUIRED)
  set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
  run(${PKG_CONFIG} --cflags --libs tightfit)
  string(STRIP "${run_output}" flags)
  separate_arguments(flags UNIX_COMMAND "${flags}")
  separate_arguments(extra UNIX_COMMAND "${CXX_FLAGS} ${LINKER_FLAGS}")
  run(${CXX} ${extra} ${consumer_src}/consumer.cpp -o ${WORK_DIR}/pkgconfig_consumer ${flags} -Wl,-rpath,${prefix}/lib)
  run(${WORK_DIR}/pkgconfig_consumer ${SCENE})
  expect_output("pkg-config")
elseif(MODE STREQUAL "subdirectory")
  run(${CMAKE_COMMAND} -S ${consumer_src} -B ${WORK_DIR}/build -DTIGHTFIT_CONSUME=subdirectory
      -DTIGHTFIT_SOURCE_DIR=${SOURCE_DIR} ${common} ${no_test_packages})
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/build --target consumer -j2)
  run(${WORK_DIR}/build/consumer ${SCENE})
  expect_output("add_subdirectory")
elseif(MODE STREQUAL "fetchcontent")
  run(${CMAKE_COMMAND} -S ${consumer_src} -B ${WORK_DIR}/build -DTIGHTFIT_CONSUME=fetchcontent
      -DTIGHTFIT_SOURCE_DIR=${SOURCE_DIR} ${common} ${no_test_packages})
  message(STATUS "FetchContent: configured without tests, benchmarks, examples or test-only packages")
else()
  message(FATAL_ERROR "MODE: unknown \"${MODE}\"")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
