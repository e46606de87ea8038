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

# LAMMPS with bdem's law against bdem's own curve of the same set-up
# (scripts/test-lammps.sh; label lammps).
if(BDEM_BUILD_TESTS)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME lammps_cpm_curve_np2
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_cpm_curve.py
                   $<TARGET_FILE:lammps_cpm_deck> $<TARGET_FILE:lmp_bdem>
                   ${PROJECT_SOURCE_DIR}/tests/data/cpm_reference/packing.txt
                   ${PROJECT_SOURCE_DIR}/tests/data/cpm_reference/bdem_curve.csv
                   ${CMAKE_CURRENT_BINARY_DIR}/cpm_np2 2)
  set_tests_properties(lammps_cpm_curve_np2 PROPERTIES LABELS lammps TIMEOUT 300)
endif()
