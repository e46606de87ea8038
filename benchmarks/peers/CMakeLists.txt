# The bdem half of the YADE comparison (docs/PEERS.md); the YADE half is
# yade_cpm_compression.py, run by the Debian yade binary.
add_executable(bdem_cpm_compression bdem_cpm_compression.cpp)
target_link_libraries(bdem_cpm_compression PRIVATE bdem::bdem bdem_dev_flags)
target_include_directories(bdem_cpm_compression PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# A tiny run under CTest (label smoke): the tiny sample of tests/data/smoke, 400 steps.
if(BDEM_BUILD_TESTS)
  include(${PROJECT_SOURCE_DIR}/cmake/BdemSmokeTest.cmake)
  bdem_smoke_test(bdem_cpm_compression_tiny 0 "out/curve.csv>|out/timing.csv>"
    $<TARGET_FILE:bdem_cpm_compression> --packing ${PROJECT_SOURCE_DIR}/tests/data/smoke/tiny_packing.txt
    --out out --max-steps 400 --output-every 100 --threads 1)
endif()
