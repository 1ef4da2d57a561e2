# Writes OUT (a C++ file defining groove_version_string()) from `git describe`,
# plus a hash of the uncommitted changes when the tree is dirty, so that the run
# cache never mistakes one build for another. Run at every build; rewrites OUT
# only when the text changes (no needless relinks).
execute_process(COMMAND git describe --always --dirty --tags WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT describe)
  set(describe "unknown")
endif()
if(describe MATCHES "-dirty$")
  execute_process(COMMAND git diff HEAD WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE diff ERROR_QUIET)
  string(SHA1 h "${diff}")
  string(SUBSTRING "${h}" 0 8 h)
  set(describe "${describe}-${h}")
endif()
set(text "const char* groove_version_string() { return \"${VERSION}+${describe}\"; }\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()
