find_package(GTest REQUIRED)
include(GoogleTest)

# groove_add_test(NAME SOURCES... LIBS ...): one GoogleTest executable, its cases
# registered with ctest individually.
function(groove_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE GROOVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(TARGET groove)
    target_compile_definitions(${name} PRIVATE GROOVE_BINARY="$<TARGET_FILE:groove>")
  endif()
  # ctest -j runs tests side by side, each on every core: OpenMP threads that spin at
  # barriers while another process needs the core slowed the explicit integrator's
  # tests from 6 s to over 300 s; passive waiting keeps them near their own time.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=passive")
endfunction()

set(GROOVE_TEST_LAYERS geometry solver calibrate optimize app regression)
if(GROOVE_GEOMETRY_ONLY)
  set(GROOVE_TEST_LAYERS geometry)
endif()
foreach(layer ${GROOVE_TEST_LAYERS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# The layers' link graph: a program of the reduced model or the design search links
# no FEM (no groove::BlockModel, no gmsh, no CHOLMOD) and no HDF5; the calibration
# reads run files (HDF5) and links Ceres (which brings its own CHOLMOD) but no FEM.
# ldd and nm of the test programs that link only those libraries.
if(NOT GROOVE_GEOMETRY_ONLY)
  foreach(check "test_reduced_model|cholmod|hdf5|gmsh" "test_design_search|cholmod|hdf5|gmsh"
                "test_calibration|gmsh")
    string(REPLACE "|" ";" parts "${check}")
    list(POP_FRONT parts program)
    list(JOIN parts "|" forbidden)
    add_test(NAME links_${program}
             COMMAND bash -c "ldd \"$1\" >/dev/null || exit 1; ldd \"$1\" | grep -Ei '${forbidden}' && exit 1; nm -C \"$1\" | grep -q 'groove::BlockModel' && { echo links the FEM; exit 1; }; exit 0"
                     _ $<TARGET_FILE:${program}>)
  endforeach()
endif()

# A bounded fuzz run of the config reader (fuzz/fuzz_config.cpp): 60 s from the
# seed corpus; a finding fails the test and leaves crash-* in build/fuzz.
if(GROOVE_FUZZ_BINARY)
  add_test(NAME fuzz_config_bounded
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
                   ${GROOVE_FUZZ_BINARY} -max_total_time=60 -rss_limit_mb=2048 -timeout=10
                   -artifact_prefix=${PROJECT_BINARY_DIR}/fuzz/ ${PROJECT_BINARY_DIR}/fuzz/corpus
                   ${PROJECT_SOURCE_DIR}/fuzz/corpus
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  set_tests_properties(fuzz_config_bounded PROPERTIES TIMEOUT 300)
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz/corpus)
endif()

# The smallest paper study end to end on a tiny mesh (H/4, 3 cycles): its sweeps,
# the snapshot pass and every picture, so the study scripts cannot rot.
if(TARGET groove)
  add_test(NAME study_traces_quick
           COMMAND ${CMAKE_COMMAND} -E env QUICK=1 OUT=${CMAKE_CURRENT_BINARY_DIR}/study_quick
                   GROOVE=$<TARGET_FILE:groove>
                   bash -c "rm -rf \"$OUT\" && ${PROJECT_SOURCE_DIR}/studies/paper/traces.sh && for f in fig2_friction_trace.png fig4_slip_maps.png fig4_precursor.gif fig5_precursor_area.png fig8_stress_maps.png fig15_acceleration.png traces_summary.json; do test -s \"$OUT/$f\" || { echo missing $f; exit 1; }; done")
  set_tests_properties(study_traces_quick PROPERTIES TIMEOUT 600)
  # the variant study on H/4: every variant, design and pressure in its tables, and
  # on the grooved block the static region carries less than the slipping one (Fig. 8)
  add_test(NAME study_paper_gap_quick
           COMMAND ${CMAKE_COMMAND} -E env QUICK=1 OUT=${CMAKE_CURRENT_BINARY_DIR}/study_gap_quick
                   GROOVE=$<TARGET_FILE:groove>
                   bash -c "rm -rf \"$OUT\" && ${PROJECT_SOURCE_DIR}/studies/paper-gap/variants.sh > /dev/null && /usr/bin/python3 -c \"import json,sys; j=json.load(open(sys.argv[1])); g=j['paper_gap']; assert len(g) == 3, g.keys(); [(v[p]['flat']['mu_M'], v[p]['grooved']['mu_M'], v[p]['slope']) for k in ('paper_gap', 'paper_gap_fine', 'paper_gap_L2') for v in j[k].values() for p in ('0.003', '0.006')]; s=list(j['stress_U3'].values()); assert len(s) == 4 and all(x['sigma_static'] < x['sigma_slip'] for x in s), s\" \"$OUT/paper_gap.json\"")
  set_tests_properties(study_paper_gap_quick PROPERTIES TIMEOUT 600)
endif()

# docs/cli.md and docs/config.md are generated from --help (scripts/cli-docs.py): a
# flag added, removed or changed without regenerating them fails here.
find_package(Python3 COMPONENTS Interpreter)
if(TARGET groove AND Python3_Interpreter_FOUND)
  add_test(NAME docs_cli_current
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/cli-docs.py --check
                   --groove $<TARGET_FILE:groove>)
endif()

# The run file's XDMF opened by a real reader (meshio, python3-meshio) and checked
# against the HDF5 data it points at.
if(TARGET groove AND EXISTS /usr/bin/python3)
  add_test(NAME xdmf_read_by_meshio
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/app/xdmf_check.py
                   $<TARGET_FILE:groove> ${CMAKE_CURRENT_BINARY_DIR}/xdmf_check)
endif()

# The run file and the sweep index against docs/run-file.md (h5py and pandas): every
# documented object with its type and units, nothing undocumented, the index a table.
if(TARGET groove AND EXISTS /usr/bin/python3)
  add_test(NAME run_file_schema
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/app/schema_check.py
                   $<TARGET_FILE:groove> ${CMAKE_CURRENT_BINARY_DIR}/schema_check
                   ${PROJECT_SOURCE_DIR}/docs/run-file.md)
endif()

# The installed package used from outside, and the version of a tree without git.
if(TARGET groove)
  add_subdirectory(install)
endif()
