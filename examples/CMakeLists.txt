# Every examples/*.cpp is one driver. The drivers (not the library) read
# JSON parameter files with nlohmann_json where it is found.
find_package(nlohmann_json 3 QUIET)
file(GLOB BDEM_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS BDEM_EXAMPLE_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE bdem::bdem bdem_dev_flags)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Without --config, the drivers read the shipped default parameter files.
  target_compile_definitions(${name} PRIVATE BDEM_EXAMPLES_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/configs")
  if(nlohmann_json_FOUND)
    target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
    target_compile_definitions(${name} PRIVATE BDEM_HAS_JSON=1)
  endif()
endforeach()

# Every driver runs at a tiny size under CTest (seconds): its exit status,
# and its outputs there with their first columns (cmake/smoke_test.cmake).
# The compression runs and calibrate use a 247-particle sample,
# tests/data/smoke/tiny_packing.txt, which the make_packing test's options write.
if(BDEM_BUILD_TESTS AND nlohmann_json_FOUND)
  include(${PROJECT_SOURCE_DIR}/cmake/BdemSmokeTest.cmake)
  set(smoke ${PROJECT_SOURCE_DIR}/tests/data/smoke)
  bdem_smoke_test(example_make_packing 0
    "tiny_packing.txt># bdem-packing-text 1|tiny_packing.txt># domain: cylinder diameter 0.016 height|stdout.txt>particles)"
    $<TARGET_FILE:make_packing> --out tiny_packing.txt --diameter 16e-3 --height 32e-3 --aggregate-min 3e-3
    --aggregate-max 4.5e-3 --sieve-intervals 2 --aggregate-fraction 0.3 --mortar-rmin 1e-3 --mortar-rmax 1.4e-3
    --solid-fraction 0.5 --seed 3 --profile 4e-3)
  foreach(kind cyclic monotonic)
    bdem_smoke_test(example_${kind}_compression 0
      "out/curve.csv>step,time,segment,cycle,strain,stress|out/cycles.csv>cycle,eps_un|out/crack_events.csv>bond,i,j|out/summary.json>\"program\": \"${kind}_compression\"|out/series.pvd>vtk/0_initial_particles.vtu|out/vtk/0_initial_particles.vtu>|stdout.txt>done: "
      $<TARGET_FILE:${kind}_compression> --config ${smoke}/${kind}_tiny.json --out out --threads 1)
  endforeach()
  bdem_smoke_test(example_cyclic_compression_help 0 "stdout.txt>--resume DIR"
    $<TARGET_FILE:cyclic_compression> --help)
  # 1: did not converge in one run (the tiny sample is far from the targets).
  bdem_smoke_test(example_calibrate 0,1
    "cal/calibrated.json>\"protocol\"|cal/calibration_report.json>\"best_run\"|cal/run1_curve.csv>step,time|cal/tension_curve.csv>step,time"
    $<TARGET_FILE:calibrate> --config ${smoke}/monotonic_tiny.json --out cal --max-runs 1 --threads 1
    --tension-rate 4 --fracture-strain 1e-3)
  bdem_smoke_test(example_calibrate_tension 0,1
    "calt/calibration_report.json>\"tensile_strength_t\"|calt/run1_tension_curve.csv>step,time|calt/tension_curve.csv>step,time"
    $<TARGET_FILE:calibrate> --config ${smoke}/monotonic_tiny.json --out calt --max-runs 1 --threads 1
    --fit-tension --tension-rate 4 --tension-strain 5e-4 --fracture-strain 1e-3)
endif()
