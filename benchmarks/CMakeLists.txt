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

# The YADE comparison driver (docs/PEERS.md), built only when asked:
# cmake -DBDEM_BUILD_PEERS=ON, target bdem_cpm_compression.
option(BDEM_BUILD_PEERS "Build the YADE comparison driver (benchmarks/peers)" OFF)
if(BDEM_BUILD_PEERS)
  add_subdirectory(peers)
endif()
