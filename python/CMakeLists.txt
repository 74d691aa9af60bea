# The Python package `tightfit`: the compiled core _tightfit (src/module.cpp) and the pure-Python
# package around it (tightfit/).  In the build tree the package is assembled in
# ${CMAKE_BINARY_DIR}/python/tightfit, so that PYTHONPATH=build/python imports it; `cmake --install`
# puts it in ${TIGHTFIT_PYTHON_INSTALL_DIR}/tightfit under the prefix (component "python").
set(TIGHTFIT_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Folder under the install prefix that receives the Python package (put it on PYTHONPATH)")
set(TIGHTFIT_PYTHON_BUILD_DIR ${CMAKE_BINARY_DIR}/python)

# NO_EXTRAS: no link-time optimization (a slow link on the shared 2-core machine); symbols stay hidden.
pybind11_add_module(_tightfit MODULE NO_EXTRAS src/module.cpp)
target_link_libraries(_tightfit PRIVATE tightfit_lib)
target_compile_options(_tightfit PRIVATE ${TIGHTFIT_WARNINGS})
set_target_properties(_tightfit PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TIGHTFIT_PYTHON_BUILD_DIR}/tightfit)

set(TIGHTFIT_PYTHON_SOURCES tightfit/__init__.py tightfit/_batch.py)
foreach(f IN LISTS TIGHTFIT_PYTHON_SOURCES)
  configure_file(${f} ${TIGHTFIT_PYTHON_BUILD_DIR}/${f} COPYONLY)
endforeach()

install(TARGETS _tightfit LIBRARY DESTINATION ${TIGHTFIT_PYTHON_INSTALL_DIR}/tightfit COMPONENT python)
install(FILES ${TIGHTFIT_PYTHON_SOURCES} DESTINATION ${TIGHTFIT_PYTHON_INSTALL_DIR}/tightfit COMPONENT python)

if(TIGHTFIT_BUILD_TESTS)
  # pytest files, one ctest test each, with the build tree's package first on PYTHONPATH.
  set(env
    "PYTHONPATH=${TIGHTFIT_PYTHON_BUILD_DIR}:${CMAKE_CURRENT_SOURCE_DIR}/tests"
    "TIGHTFIT_SCENES_DIR=${PROJECT_SOURCE_DIR}/examples/scenes"
    "TIGHTFIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "TIGHTFIT_BINARY_DIR=${CMAKE_BINARY_DIR}")
  foreach(name module dask example install)
    add_test(NAME Python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${name}.py)
    set_tests_properties(Python.${name} PROPERTIES ENVIRONMENT "${env}" TIMEOUT 300)
  endforeach()
endif()
