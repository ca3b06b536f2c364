find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: every tests/unit/*.cpp goes into one executable; each TEST is its own CTest test.
file(GLOB GRANFLOW_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(unit_tests ${GRANFLOW_UNIT_TESTS} test_main.cpp)
target_link_libraries(unit_tests PRIVATE granflow granflow_warnings GTest::gtest)
target_include_directories(unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(unit_tests PRIVATE
  GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  GRANFLOW_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_subdirectory(integration)

# The code follows .clang-format (a test, so CI fails on unformatted code).
find_program(CLANG_FORMAT_EXECUTABLE clang-format)
if(CLANG_FORMAT_EXECUTABLE)
  add_test(NAME format_check
           COMMAND bash -c "git ls-files '*.cpp' '*.hpp' | xargs '${CLANG_FORMAT_EXECUTABLE}' --dry-run --Werror"
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(format_check PROPERTIES LABELS "style")
endif()

# Layers only point down (issue 24): every #include "granflow/..." in src/ and app/, against the
# order in tests/structure/check_layers.py (docs/architecture.md, "Layers").
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME include_layers
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/structure/check_layers.py
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(include_layers PROPERTIES LABELS "style" TIMEOUT 60)
# Every PETSc option the code reads is listed by `granflow run CASE -help` with its default.
add_test(NAME options_help
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/structure/check_options.py
                 $<TARGET_FILE:granflow_cli> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/cases/hydrostatic.yaml)
set_tests_properties(options_help PROPERTIES LABELS "cli" TIMEOUT 120)
