# The Python extension module _granflow (bindings.cpp), built into build/python/ beside nothing
# else: the pure-Python package is python/granflow/, and scripts/install-python.sh points the
# interpreters at both folders. Built against Debian's Python (/usr/bin/python3), whose NumPy and
# pandas the package uses.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_granflow bindings.cpp)
target_link_libraries(_granflow PRIVATE granflow granflow_warnings)
target_compile_definitions(_granflow PRIVATE GRANFLOW_CLI_EXECUTABLE="$<TARGET_FILE:granflow_cli>")
set_target_properties(_granflow PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
add_dependencies(_granflow granflow_cli)

# The pytest files of tests/python/, one CTest test each (label python), against this build.
if(GRANFLOW_TESTS)
  file(GLOB GRANFLOW_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/python/test_*.py)
  foreach(test_file ${GRANFLOW_PYTHON_TESTS})
    get_filename_component(stem ${test_file} NAME_WE)
    string(REGEX REPLACE "^test_" "" stem ${stem})
    add_test(NAME python_${stem}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    set_tests_properties(python_${stem} PROPERTIES LABELS python TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python:${CMAKE_BINARY_DIR}/python:${CMAKE_SOURCE_DIR}/tests/python;GRANFLOW_EXECUTABLE=$<TARGET_FILE:granflow_cli>;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
