# Writes OUT (a C++ file defining groove_version_string()) as VERSION+<describe>, so
# that the run cache never mistakes one build for another. <describe> is, in order:
# * `git describe` of SRC when SRC is the top of a git work tree, plus a hash of the
#   uncommitted changes when the tree is dirty;
# * in a tree made by `git archive` (a release tarball), the commit that git wrote
#   into cmake/archive-version.txt (export-subst in .gitattributes);
# * nothing in any other copy: the version is VERSION alone.
# Run at every build; rewrites OUT only when the text changes (no needless relinks).
set(describe "")
execute_process(COMMAND git rev-parse --show-toplevel WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE top OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
# A copy without .git inside another repository must not take that repository's commit.
if(rc EQUAL 0 AND top)
  file(REAL_PATH "${top}" top)
  file(REAL_PATH "${SRC}" src)
  if(top STREQUAL src)
    execute_process(COMMAND git describe --always --dirty --tags WORKING_DIRECTORY ${SRC}
                    OUTPUT_VARIABLE describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
endif()
if(describe MATCHES "-dirty$")
  execute_process(COMMAND git diff HEAD WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE diff ERROR_QUIET)
  string(SHA1 h "${diff}")
  string(SUBSTRING "${h}" 0 8 h)
  set(describe "${describe}-${h}")
endif()
if(NOT describe AND EXISTS ${SRC}/cmake/archive-version.txt)
  # Lines "commit <%h>" and "describe <%(describe:tags)>", filled in by git archive
  # (describe is empty without tags, as `git describe --always` gives the commit then).
  file(STRINGS ${SRC}/cmake/archive-version.txt lines)
  foreach(line IN LISTS lines)
    if(line MATCHES "^commit ([0-9a-f]+)$")
      set(commit "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^describe ([^$ ]+)$")
      set(describe "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  if(NOT describe AND commit)
    set(describe "${commit}")
  endif()
endif()
set(version "${VERSION}")
if(describe)
  set(version "${VERSION}+${describe}")
endif()
set(text "const char* groove_version_string() { return \"${version}\"; }\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()
