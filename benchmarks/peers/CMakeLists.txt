# The bdem half of the YADE comparison (docs/PEERS.md); the YADE half is
# yade_cpm_compression.py, run by the Debian yade binary.
add_executable(bdem_cpm_compression bdem_cpm_compression.cpp)
target_link_libraries(bdem_cpm_compression PRIVATE bdem::bdem bdem_dev_flags)
target_include_directories(bdem_cpm_compression PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
