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
