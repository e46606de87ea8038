# Every tests/test_*.cpp is one plain CTest executable that fails by exit
# code; a test that cannot run here (e.g. CGAL missing) exits 77 (skipped).
file(GLOB BDEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src IN LISTS BDEM_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE bdem::bdem bdem_dev_flags)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
  # Tests that run whole compression tests: skipped in the sanitizer run.
  if(name MATCHES "calibration|cyclic_prediction|rate_independence")
    set_tests_properties(${name} PROPERTIES LABELS long)
  endif()
endforeach()

# Tests that run the compression drivers as subprocesses get their paths
# (the examples are added after the tests: generator expressions resolve late).
if(BDEM_BUILD_EXAMPLES)
  foreach(name test_checkpoint_restart test_run_guards)
    if(TARGET ${name})
      target_compile_definitions(${name} PRIVATE
        BDEM_CYCLIC_DRIVER="$<TARGET_FILE:cyclic_compression>"
        BDEM_MONOTONIC_DRIVER="$<TARGET_FILE:monotonic_compression>")
      add_dependencies(${name} cyclic_compression monotonic_compression)
    endif()
  endforeach()
endif()

# Every public header compiles on its own: one object target and one CTest
# per header, built on demand by the test. The *json* headers need
# nlohmann-json (nothing else in the library does): skipped without it.
find_package(nlohmann_json 3 QUIET)
file(GLOB_RECURSE BDEM_HEADERS CONFIGURE_DEPENDS
     RELATIVE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include/bdem/*.hpp)
foreach(header IN LISTS BDEM_HEADERS)
  if(NOT BDEM_HAS_CGAL AND header MATCHES "cgal")
    continue()
  endif()
  if(NOT nlohmann_json_FOUND AND header MATCHES "json")
    continue()
  endif()
  string(REGEX REPLACE "[/.]" "_" target ${header})
  set(target "header_${target}")
  set(src ${CMAKE_CURRENT_BINARY_DIR}/headers/${target}.cpp)
  file(WRITE ${src}.in "#include <${header}>\n#include <${header}>\nint main() { return 0; }\n")
  configure_file(${src}.in ${src} COPYONLY)
  add_executable(${target} EXCLUDE_FROM_ALL ${src})
  target_link_libraries(${target} PRIVATE bdem::bdem bdem_dev_flags)
  if(header MATCHES "json")
    target_link_libraries(${target} PRIVATE nlohmann_json::nlohmann_json)
  endif()
  add_test(NAME ${target}
           COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target ${target})
  set_tests_properties(${target} PROPERTIES LABELS header)
endforeach()

# The layout of include/bdem: core/ includes only core/, the parallel/
# kernels only core/ and each other, no header over 600 lines
# (layers.cmake). layers_breach runs the same check on three headers that
# break each rule once, so that a check that passes everything fails.
add_test(NAME layers
         COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layers.cmake)
set(breach ${CMAKE_CURRENT_BINARY_DIR}/layers_breach)
file(WRITE ${breach}/bdem/core/upward.hpp "#pragma once\n#include <bdem/core/vector.hpp>\n #  include <bdem/laws/concepts.hpp>\n")
string(REPEAT "//\n" 601 long_text)
file(WRITE ${breach}/bdem/long.hpp "${long_text}")
file(WRITE ${breach}/bdem/parallel/lanes.hpp "#pragma once\n#include <bdem/parallel/threads.hpp>\n#include <bdem/engine/settings.hpp>\n")
add_test(NAME layers_breach
         COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${breach} -P ${CMAKE_CURRENT_SOURCE_DIR}/layers.cmake)
set_tests_properties(layers_breach PROPERTIES PASS_REGULAR_EXPRESSION
  "bdem/core/upward.hpp includes <bdem/laws/concepts.hpp>[^\n]*\nbdem/long.hpp has 601 lines[^\n]*\nbdem/parallel/lanes.hpp includes <bdem/engine/settings.hpp>[^\n]*\n.*layers: 3 breach")

# A downstream project consumes the installed package (find_package(bdem)).
add_test(NAME install_and_consume
         COMMAND ${CMAKE_COMMAND}
           -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
           -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream
           -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run.cmake)
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 600 LABELS install)
