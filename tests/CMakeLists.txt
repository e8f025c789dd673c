include(GoogleTest)

# Where the shared test data lives (../shared beside the checkout); A3SYN_SHARED overrides
# at run time. Tests that need it skip with the reason when it is absent.
set(A3SYN_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "shared test data")

# The paths are compiled into support/test_paths.cpp alone (never a -D on every test file), so
# test objects are the same in every clone and ccache hits across checkouts.
add_library(a3syn_test_support STATIC support/test_paths.cpp)
target_include_directories(a3syn_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(a3syn_test_support PRIVATE
  A3SYN_SHARED_DIR="${A3SYN_SHARED_DIR}"
  A3SYN_BINARY_DIR="${PROJECT_BINARY_DIR}"
  A3SYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  A3SYN_CLI_PATH="$<TARGET_FILE:a3syn>")
target_link_libraries(a3syn_test_support PUBLIC GTest::gtest GTest::gtest_main a3syn_warnings)

# a3syn_add_test(name SOURCES ... LIBS ...): one GoogleTest executable per module.
function(a3syn_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} a3syn_test_support)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(core)
add_subdirectory(asset)
add_subdirectory(rig)
add_subdirectory(scene)
add_subdirectory(render)
add_subdirectory(corr)
add_subdirectory(optim)
add_subdirectory(pipeline)
add_subdirectory(cli)
add_subdirectory(hardening)
add_subdirectory(blender)
add_subdirectory(bench)

# Module dependencies point down DESIGN.md section 3's order (tools/check_deps.py), and the
# check itself fails on an arrow that points up.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME check_deps COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_deps.py
    ${PROJECT_SOURCE_DIR})
  add_test(NAME check_deps_selftest
    COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_deps_test.py)
  # Every `a3syn ...` example of README.md, as written, in a fresh clone (issue 11 item 6).
  add_test(NAME readme_examples
    COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/readme_examples.py
      --binary $<TARGET_FILE:a3syn> --source ${PROJECT_SOURCE_DIR} --shared ${A3SYN_SHARED_DIR}
      --fake-servers $<TARGET_FILE:a3syn_fake_model_servers>
      --tiny-models ${CMAKE_CURRENT_BINARY_DIR}/backends/tiny_torch_models)
  set_tests_properties(readme_examples PROPERTIES TIMEOUT 1800)
else()
  message(STATUS "python3 not found: the module dependency check is not a test")
endif()
add_subdirectory(backends)
