# bdem_smoke_test(NAME RC EXPECT COMMAND...): a CTest that runs COMMAND at a
# tiny size in its own folder and checks its exit status (RC: accepted
# statuses, comma-separated) and outputs (EXPECT: "file>text|...");
# cmake/smoke_test.cmake says how. Label: smoke.
function(bdem_smoke_test name rc expect)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/smoke/${name} -DEXPECT_RC=${rc}
                   "-DEXPECT=${expect}" -P ${PROJECT_SOURCE_DIR}/cmake/smoke_test.cmake -- ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS smoke TIMEOUT 300)
endfunction()
