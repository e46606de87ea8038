# libFuzzer targets for every reader of user input (scripts/fuzz.sh builds
# and runs them): the packing text, the protocol text, the drivers' JSON
# parameter files and the checkpoint files of --resume. Only with -DBDEM_BUILD_FUZZERS=ON and clang.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "BDEM_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                  "-DCMAKE_CXX_COMPILER=clang++; the fuzz targets are not built")
  return()
endif()

set(BDEM_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -g -O1)
function(bdem_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE bdem::bdem bdem_dev_flags ${ARGN})
  target_compile_options(${name} PRIVATE ${BDEM_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${BDEM_FUZZ_FLAGS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/examples)
endfunction()

bdem_add_fuzzer(fuzz_packing_text)
bdem_add_fuzzer(fuzz_protocol_text)
bdem_add_fuzzer(fuzz_checkpoint)
find_package(nlohmann_json 3 QUIET)
if(nlohmann_json_FOUND)
  bdem_add_fuzzer(fuzz_json_config nlohmann_json::nlohmann_json)
else()
  message(WARNING "nlohmann_json not found: fuzz_json_config is not built")
endif()
