# Every benchmarks/bench_*.cpp is one benchmark binary (Google Benchmark
# where found; a bench_* file that needs it is skipped without it).
find_package(benchmark QUIET)
file(GLOB BDEM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src IN LISTS BDEM_BENCH_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  file(READ ${src} text)
  string(FIND "${text}" "benchmark/benchmark.h" uses_gbench)
  if(uses_gbench GREATER -1 AND NOT benchmark_FOUND)
    message(STATUS "bdem: ${name} skipped (Google Benchmark not found)")
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE bdem::bdem bdem_dev_flags)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE BDEM_CXX_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE}")
  if(uses_gbench GREATER -1)
    target_link_libraries(${name} PRIVATE benchmark::benchmark)
  endif()
endforeach()

# Every benchmark runs at a tiny size under CTest (seconds; label smoke):
# its exit status and the figures it prints (cmake/smoke_test.cmake), on
# the 247-particle sample of tests/data/smoke where it reads a packing.
if(BDEM_BUILD_TESTS)
  include(${PROJECT_SOURCE_DIR}/cmake/BdemSmokeTest.cmake)
  set(tiny ${PROJECT_SOURCE_DIR}/tests/data/smoke/tiny_packing.txt)
  set(gbench_tiny --benchmark_min_time=0.01 --benchmark_format=json --benchmark_out=results.json)
  if(TARGET bench_bond_kernels)
    bdem_smoke_test(bench_bond_kernels_tiny 0 "results.json>\"items_per_second\"|results.json>bonds:1000/threads:1/"
      $<TARGET_FILE:bench_bond_kernels> --benchmark_filter=bonds:1000/threads:1/ ${gbench_tiny})
  endif()
  if(TARGET bench_neighbour_search)
    bdem_smoke_test(bench_neighbour_search_tiny 0
      "results.json>eq1/CellGridSearch/tiny_packing.txt/|results.json>bonding/CellGridSearch/1000/"
      $<TARGET_FILE:bench_neighbour_search> --packing ${tiny} --benchmark_filter=/1000/|tiny ${gbench_tiny})
  endif()
  bdem_smoke_test(bench_integrator_tiny 0 "stdout.txt>particles 1000 ns_per_particle"
    $<TARGET_FILE:bench_integrator> 1000)
  bdem_smoke_test(bench_packing_tiny 0 "stdout.txt>default sample (40 x 80 mm)|stdout.txt>us/(N ln N)"
    $<TARGET_FILE:bench_packing> --sizes 1000 --no-paper --threads 1)
  bdem_smoke_test(bench_quasi_static_tiny 0 "stdout.txt>uniform:4    steps x"
    $<TARGET_FILE:bench_quasi_static> --packing ${tiny} --rate 5 --strain 1e-3 --configs uniform:1,uniform:4)
  bdem_smoke_test(bench_step_tiny 0 "stdout.txt>particles 247 bonds "
    $<TARGET_FILE:bench_step> --packing ${tiny} --steps 20 --repeat 1 --warmup 10 --threads 1)
  # (the post-peak case, with the bonds' rows removed as they break)
  bdem_smoke_test(bench_step_post_peak_tiny 0 "stdout.txt>post-peak: timed from strain|stdout.txt>particles 247 bonds "
    $<TARGET_FILE:bench_step> --packing ${tiny} --config ${PROJECT_SOURCE_DIR}/examples/configs/cyclic_default.json
    --crack-faces off --rate 4 --post-peak 1.3 --steps 20 --repeat 1 --warmup 10 --threads 1)
  # (forced breaks, crack faces on and off: every primed bond breaks in the
  # step it was primed for, 1 and 4 a step over 2 x 3 forced steps)
  foreach(faces on off)
    bdem_smoke_test(bench_step_force_breaks_${faces}_tiny 0
      "stdout.txt>B 1: 6 primed in 6 forced steps, broken in the step primed for: 6 of 6 (per step min 1, max 1)|stdout.txt>B 4: 24 primed in 6 forced steps, broken in the step primed for: 24 of 24 (per step min 4, max 4)|stdout.txt>forced_breaks 4 particles 247 bonds "
      $<TARGET_FILE:bench_step> --packing ${tiny} --config ${PROJECT_SOURCE_DIR}/examples/configs/cyclic_default.json
      --crack-faces ${faces} --force-breaks 1,4 --steps 3 --repeat 2 --warmup 10 --threads 1 --phases)
  endforeach()
endif()

# The YADE comparison driver (docs/PEERS.md), built only when asked:
# cmake -DBDEM_BUILD_PEERS=ON, target bdem_cpm_compression.
option(BDEM_BUILD_PEERS "Build the YADE comparison driver (benchmarks/peers)" OFF)
if(BDEM_BUILD_PEERS)
  add_subdirectory(peers)
endif()
