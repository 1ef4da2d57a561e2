# The installable package. `cmake --install build [--prefix DIR]` puts in place
#   bin/groove                         the command line
#   lib/libgroove_{core,geometry,runfile,solver,reduced,calibrate,optimize}.a
#   include/groove/                    the public headers; groove/groove.hpp has them all
#   lib/cmake/groove/                  grooveConfig.cmake and its version file, the
#                                      exported targets, the dependency look-up
#   lib/pkgconfig/groove.pc
#   share/groove/                      the plot scripts
#   share/doc/groove/                  LICENSE, README.md, CHANGELOG.md
# A project links groove::groove: every library, and through them every dependency.
include(CMakePackageConfigHelpers)

# The libraries in pipeline order (the top-level CMakeLists.txt adds them so).
set(GROOVE_LAYERS core geometry runfile solver reduced calibrate optimize)
list(TRANSFORM GROOVE_LAYERS PREPEND groove_ OUTPUT_VARIABLE GROOVE_LIBRARY_TARGETS)
foreach(t IN LISTS GROOVE_LIBRARY_TARGETS)
  string(REPLACE "groove_" "" name ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${name})  # groove::solver, ...
endforeach()

# groove/groove.hpp, generated from the layers' include/ folders so that it holds every
# public header, and groove/version.hpp.
set(GROOVE_GENERATED_INCLUDE ${PROJECT_BINARY_DIR}/include)
set(GROOVE_UMBRELLA_INCLUDES "")
foreach(layer IN LISTS GROOVE_LAYERS)
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/${layer}/include
       ${PROJECT_SOURCE_DIR}/${layer}/include/groove/*.hpp)
  list(SORT headers)
  foreach(h IN LISTS headers)
    string(APPEND GROOVE_UMBRELLA_INCLUDES "#include \"${h}\"\n")
  endforeach()
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/cmake/groove.hpp.in ${GROOVE_GENERATED_INCLUDE}/groove/groove.hpp @ONLY)
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${GROOVE_GENERATED_INCLUDE}/groove/version.hpp @ONLY)

add_library(groove_all INTERFACE)
add_library(groove::groove ALIAS groove_all)
set_target_properties(groove_all PROPERTIES EXPORT_NAME groove)
target_link_libraries(groove_all INTERFACE ${GROOVE_LIBRARY_TARGETS})
target_include_directories(groove_all INTERFACE $<BUILD_INTERFACE:${GROOVE_GENERATED_INCLUDE}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

set(GROOVE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/groove)
set(GROOVE_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/groove)
install(TARGETS ${GROOVE_LIBRARY_TARGETS} groove_all EXPORT grooveTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(layer IN LISTS GROOVE_LAYERS)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${layer}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES ${GROOVE_GENERATED_INCLUDE}/groove/groove.hpp ${GROOVE_GENERATED_INCLUDE}/groove/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/groove)

install(EXPORT grooveTargets NAMESPACE groove:: DESTINATION ${GROOVE_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/grooveConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/grooveConfig.cmake
                              INSTALL_DESTINATION ${GROOVE_INSTALL_CMAKEDIR}
                              PATH_VARS CMAKE_INSTALL_INCLUDEDIR GROOVE_INSTALL_DATADIR)
# 0.x: a minor release may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/grooveConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/grooveConfig.cmake ${PROJECT_BINARY_DIR}/grooveConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/grooveDependencies.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindGmsh.cmake ${PROJECT_SOURCE_DIR}/cmake/FindCHOLMOD.cmake
        DESTINATION ${GROOVE_INSTALL_CMAKEDIR})

# groove.pc: the link line of groove::groove, read off the same targets: every item of
# their link interfaces, imported targets replaced by their files, in an order where
# each library comes before those it needs (static linking). Include directories come
# from the public edges only (Eigen's). The archives are static, so Libs carries the
# dependencies too.
function(_groove_pc_visit item public)
  string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" bare "${item}")
  if(NOT bare STREQUAL item)
    set(public OFF)
  endif()
  if(bare MATCHES "\\$<")  # a condition on the consumer's configuration: none in ours
    message(WARNING "groove.pc: link item ${bare} left out")
    return()
  endif()
  if(TARGET ${bare})
    get_target_property(aliased ${bare} ALIASED_TARGET)
    if(aliased)
      set(bare ${aliased})
    endif()
    get_property(seen GLOBAL PROPERTY _groove_pc_seen)
    if(public)
      get_target_property(imported ${bare} IMPORTED)
      get_target_property(inc ${bare} INTERFACE_INCLUDE_DIRECTORIES)
      if(imported AND inc)
        set_property(GLOBAL APPEND PROPERTY _groove_pc_includes ${inc})
      endif()
    endif()
    if(bare IN_LIST seen)
      return()
    endif()
    set_property(GLOBAL APPEND PROPERTY _groove_pc_seen ${bare})
    get_target_property(deps ${bare} INTERFACE_LINK_LIBRARIES)
    if(deps)
      foreach(d IN LISTS deps)
        _groove_pc_visit("${d}" ${public})
      endforeach()
    endif()
    get_target_property(type ${bare} TYPE)
    get_target_property(imported ${bare} IMPORTED)
    if(type STREQUAL "INTERFACE_LIBRARY")
      return()
    elseif(NOT imported)
      set(entry "-l${bare}")
    else()
      string(TOUPPER "${CMAKE_BUILD_TYPE}" config)
      get_target_property(configs ${bare} IMPORTED_CONFIGURATIONS)
      if(NOT configs)
        set(configs "")
      endif()
      get_target_property(entry ${bare} IMPORTED_LOCATION)
      foreach(c IN ITEMS ${config} ${configs})
        get_target_property(location ${bare} IMPORTED_LOCATION_${c})
        if(location)
          set(entry ${location})
          break()
        endif()
      endforeach()
    endif()
  else()
    set(entry "${bare}")
    if(NOT bare MATCHES "^(-|/)")
      set(entry "-l${bare}")
    endif()
  endif()
  set_property(GLOBAL APPEND PROPERTY _groove_pc_order "${entry}")  # postorder
endfunction()
set_property(GLOBAL PROPERTY _groove_pc_seen "")
set_property(GLOBAL PROPERTY _groove_pc_order "")
set_property(GLOBAL PROPERTY _groove_pc_includes "")
_groove_pc_visit(groove_all ON)
get_property(order GLOBAL PROPERTY _groove_pc_order)
list(REVERSE order)  # each item before everything it needs
get_property(includes GLOBAL PROPERTY _groove_pc_includes)
list(REMOVE_DUPLICATES includes)
set(ours "")
set(theirs "")
foreach(entry IN LISTS order)
  string(REGEX REPLACE "^-lgroove_" "" name "${entry}")
  if(NOT name STREQUAL entry)
    list(APPEND ours "${entry}")
  elseif(NOT entry IN_LIST theirs)
    list(APPEND theirs "${entry}")
  endif()
endforeach()
list(TRANSFORM includes PREPEND "-I")
list(JOIN includes " " GROOVE_PC_CFLAGS)
list(JOIN ours " " GROOVE_PC_LIBS)
list(JOIN theirs " " GROOVE_PC_DEPENDENCY_LIBS)
file(RELATIVE_PATH GROOVE_PC_PREFIX_FROM_PCDIR /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(${PROJECT_SOURCE_DIR}/cmake/groove.pc.in ${PROJECT_BINARY_DIR}/groove.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/groove.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The plot scripts (their header says how to run them) and the licence. `groove optimize
# --plot` finds plot_trace.py here, relative to its own binary.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/studies/fem/plot_trace.py
                 ${PROJECT_SOURCE_DIR}/studies/calibrate/plot_collapse.py
        DESTINATION ${GROOVE_INSTALL_DATADIR})
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
