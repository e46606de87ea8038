# lmp_bdem: LAMMPS with bdem's bond laws (BDEM_BUILD_LAMMPS; docs/LAMMPS.md).
find_package(LAMMPS REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)

add_executable(lmp_bdem lmp_bdem.cpp)
target_link_libraries(lmp_bdem PRIVATE bdem::bdem LAMMPS::lammps MPI::MPI_CXX fmt::fmt)
# LAMMPS' headers warn under -Wpedantic; bdem's own code is checked elsewhere.
target_compile_options(lmp_bdem PRIVATE -Wall)

# The YADE-style uniaxial compression of docs/PEERS.md as a LAMMPS input.
add_executable(lammps_cpm_deck lammps_cpm_deck.cpp)
target_link_libraries(lammps_cpm_deck PRIVATE bdem::bdem bdem_dev_flags)
target_include_directories(lammps_cpm_deck PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks/peers)



# The concrete model under the same strainer, as a LAMMPS input and in bdem.
find_package(nlohmann_json REQUIRED)
add_executable(lammps_concrete lammps_concrete.cpp)
target_link_libraries(lammps_concrete PRIVATE bdem::bdem bdem_dev_flags nlohmann_json::nlohmann_json)
target_include_directories(lammps_concrete PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks/peers)

# summary.json of a strainer curve, as bdem's rig computes E, f_c, eps_c.
add_executable(lammps_summary lammps_summary.cpp)
target_link_libraries(lammps_summary PRIVATE bdem::bdem bdem_dev_flags)

# LAMMPS with bdem's laws against bdem's own curves of the same set-ups
# (scripts/test-lammps.sh; label lammps): the CPM law on the 696-sphere
# peer sample (bdem's curve is the one test_cpm_reference_curve keeps), and
# the concrete model on a small generated cylinder (bdem runs it first).
if(BDEM_BUILD_TESTS)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(check ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_lammps_curve.py $<TARGET_FILE:lmp_bdem>)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/cpm_np2)
  add_test(NAME lammps_cpm_curve_np2
           COMMAND ${check} ${work} 2 ${PROJECT_SOURCE_DIR}/tests/data/cpm_reference/bdem_curve.csv --
                   $<TARGET_FILE:lammps_cpm_deck> --packing ${PROJECT_SOURCE_DIR}/tests/data/cpm_reference/packing.txt
                   --out ${work} --strain-rate 2.5 --max-strain 2.1e-3)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/concrete_np2)
  add_test(NAME lammps_concrete_curve_np2
           COMMAND ${check} ${work} 2 ${work}/bdem/curve.csv --
                   $<TARGET_FILE:lammps_concrete> --config ${PROJECT_SOURCE_DIR}/examples/configs/monotonic_default.json
                   --diameter 0.02 --height 0.04 --out ${work} --bdem ${work}/bdem --max-strain 2.6e-3
                   --output-every 50)
  # The cyclic protocol of the shipped cyclic file, cut at 2.2e-3: the
  # unloading from 1.1e-3 (at this small sample's peak), the reload to
  # sigma_min and the reload through the peak, both codes. Not further:
  # past the peak the two codes break different bonds (418 against 444 at
  # the next stress-triggered turn, 5 %, with the 75 x 150 mm calibration),
  # so that turn moves by rows; a row-by-row comparison holds only while
  # the damage states agree (the broken-bond count at the peak is checked).
  set(work ${CMAKE_CURRENT_BINARY_DIR}/concrete_cyclic_np2)
  add_test(NAME lammps_concrete_cyclic_np2
           COMMAND ${check} ${work} 2 ${work}/bdem/curve.csv --
                   $<TARGET_FILE:lammps_concrete> --config ${PROJECT_SOURCE_DIR}/examples/configs/cyclic_default.json
                   --diameter 0.02 --height 0.04 --out ${work} --bdem ${work}/bdem --max-strain 2.2e-3)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/restart)
  add_test(NAME lammps_restart_np2_np3
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_lammps_restart.py $<TARGET_FILE:lmp_bdem>
                   ${work} -- $<TARGET_FILE:lammps_cpm_deck>
                   --packing ${PROJECT_SOURCE_DIR}/tests/data/cpm_reference/packing.txt --out ${work}
                   --strain-rate 2.5 --max-strain 1.2e-3)
  set_tests_properties(lammps_cpm_curve_np2 lammps_concrete_curve_np2 lammps_concrete_cyclic_np2
                       lammps_restart_np2_np3
                       PROPERTIES LABELS lammps TIMEOUT 600)
endif()
