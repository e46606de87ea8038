# The layout of include/bdem (DESIGN.md, Layout; docs/ENGINE.md, "Layers"),
# checked on the headers' own text:
#  1. a header in core/ includes no bdem header outside core/ (core is the
#     lowest layer: stores, vectors, phase table, errors);
#  2. the kernels of parallel/ that layers below the engine include (the
#     thread waits, the vector lanes, prefetch, pair kinematics, the bond
#     batch) include only core/ and each other;
#  3. no header is longer than 600 lines (issue 24).
# Usage: cmake -DINCLUDE_DIR=<folder that holds bdem/> -P layers.cmake
# Prints every breach and fails; prints "layers: ok" otherwise.
if(NOT INCLUDE_DIR)
  message(FATAL_ERROR "layers.cmake: set -DINCLUDE_DIR=<folder that holds bdem/>")
endif()

set(max_lines 600)
set(kernels threads lanes prefetch pair_kinematics bond_batch)

file(GLOB_RECURSE headers RELATIVE ${INCLUDE_DIR} ${INCLUDE_DIR}/bdem/*.hpp)
list(LENGTH headers count)
if(count EQUAL 0)
  message(FATAL_ERROR "layers.cmake: no headers under ${INCLUDE_DIR}/bdem")
endif()

set(problems 0)
foreach(header IN LISTS headers)
  file(READ ${INCLUDE_DIR}/${header} text)
  string(REGEX MATCHALL "\n" newlines "${text}")
  list(LENGTH newlines lines)
  if(lines GREATER max_lines)
    message("${header} has ${lines} lines (at most ${max_lines})")
    math(EXPR problems "${problems} + 1")
  endif()

  # Which rule binds this header, if any.
  set(allowed "")
  if(header MATCHES "^bdem/core/")
    set(allowed "^core/")
    set(rule "a core/ header includes only core/")
  else()
    foreach(k IN LISTS kernels)
      if(header STREQUAL "bdem/parallel/${k}.hpp")
        string(JOIN "|" alternatives ${kernels})
        set(allowed "^(core/|parallel/(${alternatives})\\.hpp$)")
        set(rule "a parallel/ kernel includes only core/ and the other kernels")
      endif()
    endforeach()
  endif()
  if(allowed STREQUAL "")
    continue()
  endif()

  string(REGEX MATCHALL "(^|\n)[ \t]*#[ \t]*include[ \t]*<bdem/[^>\n]*>" includes "${text}")
  foreach(line IN LISTS includes)
    string(REGEX REPLACE ".*<bdem/([^>]*)>.*" "\\1" included "${line}")
    if(NOT included MATCHES "${allowed}")
      message("${header} includes <bdem/${included}> (${rule})")
      math(EXPR problems "${problems} + 1")
    endif()
  endforeach()
endforeach()

if(problems GREATER 0)
  message(FATAL_ERROR "layers: ${problems} breach(es) of the layout in ${count} headers")
endif()
message("layers: ok (${count} headers)")
