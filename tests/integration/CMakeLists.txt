# Integration tests: MPI grid checks and end-to-end runs of the granflow program.
# OpenMPI refuses to run as root (CI and these machines run as root) unless told it may.
set(GRANFLOW_MPI_ENV
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  OMPI_MCA_btl_vader_single_copy_mechanism=none)

add_executable(grid_ghosts grid_ghosts.cpp)
target_link_libraries(grid_ghosts PRIVATE granflow granflow_warnings)
target_include_directories(grid_ghosts PRIVATE ${CMAKE_SOURCE_DIR}/tests)
foreach(ranks 1 2 4)
  add_test(NAME grid_ghosts_np${ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${ranks} $<TARGET_FILE:grid_ghosts>)
  set_tests_properties(grid_ghosts_np${ranks} PROPERTIES LABELS "mpi" ENVIRONMENT "${GRANFLOW_MPI_ENV}"
                       TIMEOUT 120)
endforeach()

# The structured multigrid preconditioners on 1-4 ranks: pressure and implicit viscous solves.
foreach(program pressure_ranks viscous_ranks)
  add_executable(${program} ${program}.cpp)
  target_link_libraries(${program} PRIVATE granflow granflow_warnings)
  target_include_directories(${program} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  foreach(ranks 1 2 3 4)
    add_test(NAME ${program}_np${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${ranks} $<TARGET_FILE:${program}>)
    set_tests_properties(${program}_np${ranks} PROPERTIES LABELS "mpi" ENVIRONMENT "${GRANFLOW_MPI_ENV}"
                         TIMEOUT 120)
  endforeach()
endforeach()

# A write that fails on one rank makes every rank throw (issue 19): 2 and 3 ranks.
add_executable(collective_write collective_write.cpp)
target_link_libraries(collective_write PRIVATE granflow granflow_warnings)
target_include_directories(collective_write PRIVATE ${CMAKE_SOURCE_DIR}/tests)
foreach(ranks 2 3)
  add_test(NAME collective_write_np${ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${ranks} $<TARGET_FILE:collective_write>)
  set_tests_properties(collective_write_np${ranks} PROPERTIES LABELS "mpi" ENVIRONMENT
                       "${GRANFLOW_MPI_ENV}" TIMEOUT 60)
endforeach()

add_executable(vtk_compare ${CMAKE_SOURCE_DIR}/tests/tools/vtk_compare.cpp)
target_link_libraries(vtk_compare PRIVATE granflow_warnings)

# One CTest test PREFIX_SCENARIO per scenario of the end-to-end script PREFIX_test.sh (label
# "cli"); a scenario that exits 77 is reported as skipped.
function(granflow_script_tests prefix)
  foreach(scenario ${ARGN})
    add_test(NAME ${prefix}_${scenario}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${prefix}_test.sh ${scenario}
                     ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
    set_tests_properties(${prefix}_${scenario} PROPERTIES LABELS "cli" ENVIRONMENT
                         "${GRANFLOW_MPI_ENV}" TIMEOUT 300 SKIP_RETURN_CODE 77)
  endforeach()
endfunction()

granflow_script_tests(cli help_version check run_outputs parallel_identical restart sigterm
                      divergence example coupled_restart plot_saturated figures)

add_executable(dambreak_compare ${CMAKE_SOURCE_DIR}/tests/tools/dambreak_compare.cpp)
target_link_libraries(dambreak_compare PRIVATE granflow_warnings)

add_executable(two_phase_checks two_phase_checks.cpp)
target_link_libraries(two_phase_checks PRIVATE granflow granflow_warnings)
foreach(ranks 1 2)
  add_test(NAME two_phase_checks_np${ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${ranks} $<TARGET_FILE:two_phase_checks>)
  set_tests_properties(two_phase_checks_np${ranks} PROPERTIES LABELS "mpi;two_phase"
                       ENVIRONMENT "${GRANFLOW_MPI_ENV}" TIMEOUT 300)
endforeach()

# Validation against experiments (tens of seconds in Release): label "validation", which the
# sanitizer pass of scripts/test.sh leaves out.
add_test(NAME validation_dam_break
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh dam_break ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(validation_dam_break PROPERTIES LABELS "validation" ENVIRONMENT
                     "${GRANFLOW_MPI_ENV}" TIMEOUT 900)
add_test(NAME validation_granular_column
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh granular_column ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(validation_granular_column PROPERTIES LABELS "validation" ENVIRONMENT
                     "${GRANFLOW_MPI_ENV}" TIMEOUT 900)
add_test(NAME validation_granular_sensitivity
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh granular_sensitivity ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(validation_granular_sensitivity PROPERTIES LABELS "validation" ENVIRONMENT
                     "${GRANFLOW_MPI_ENV}" TIMEOUT 1200)
# Three full-reservoir Rebillout runs (minutes): label "long" (CI sets GRANFLOW_LONG_TESTS=1).
add_test(NAME validation_rebillout_slopes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh rebillout_slopes ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(validation_rebillout_slopes PROPERTIES LABELS "validation;long" ENVIRONMENT
                     "${GRANFLOW_MPI_ENV}" TIMEOUT 1800)
# Five Mangeney runs (minutes): the mu(I) parameter trends of sec. 4.10.1, label "long".
add_test(NAME validation_mangeney_sensitivity
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh mangeney_sensitivity ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(validation_mangeney_sensitivity PROPERTIES LABELS "validation;long" ENVIRONMENT
                     "${GRANFLOW_MPI_ENV}" TIMEOUT 1800)

# Porous-medium verification (issue 5): Darcy column, still block, volume (seconds).
add_executable(porous_checks porous_checks.cpp)
target_link_libraries(porous_checks PRIVATE granflow granflow_warnings)
foreach(ranks 1 2)
  add_test(NAME porous_checks_np${ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${ranks} $<TARGET_FILE:porous_checks>)
  set_tests_properties(porous_checks_np${ranks} PROPERTIES LABELS "mpi;porous"
                       ENVIRONMENT "${GRANFLOW_MPI_ENV}" TIMEOUT 300)
endforeach()

# Porous-medium validation (issue 5): steady urea drainage vs Dupuit-Charny, Lin (1998) dam break,
# the seepage-face domain of the transient urea case vs the full channel (about 90 s).
add_executable(porous_validation porous_validation.cpp)
target_link_libraries(porous_validation PRIVATE granflow granflow_warnings)
foreach(scenario dupuit lin truncation)
  add_test(NAME validation_porous_${scenario}
           COMMAND $<TARGET_FILE:porous_validation> ${scenario} ${CMAKE_SOURCE_DIR})
  set_tests_properties(validation_porous_${scenario} PROPERTIES LABELS "validation"
                       ENVIRONMENT "${GRANFLOW_MPI_ENV}" TIMEOUT 1200)
endforeach()

# Richards solver verification (issue 6): one CTest test per check, seconds each.
add_executable(richards_checks richards_checks.cpp)
target_link_libraries(richards_checks PRIVATE granflow granflow_warnings)
target_compile_definitions(richards_checks PRIVATE GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           GRANFLOW_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")
foreach(check celia2 celia1 picard_newton seepage urea restart switching column3d
              flux_fixed steep_dry urea_picard)
  add_test(NAME richards_${check} COMMAND $<TARGET_FILE:richards_checks> ${check})
  set_tests_properties(richards_${check} PROPERTIES LABELS "richards" ENVIRONMENT
                       "${GRANFLOW_MPI_ENV}" TIMEOUT 300)
endforeach()
add_test(NAME richards_ranks
         COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np 2 $<TARGET_FILE:richards_checks> ranks)
set_tests_properties(richards_ranks PROPERTIES LABELS "mpi;richards" ENVIRONMENT
                     "${GRANFLOW_MPI_ENV}" TIMEOUT 300)
# The steady urea case to 2 h (about 5-10 s serial).
add_test(NAME validation_richards_urea_steady COMMAND $<TARGET_FILE:richards_checks> urea_steady)
set_tests_properties(validation_richards_urea_steady PROPERTIES LABELS "validation;richards"
                     ENVIRONMENT "${GRANFLOW_MPI_ENV}" TIMEOUT 900)
# The urea transient as shipped (1 cm cells, 40 min; about 10-20 s serial).
add_test(NAME validation_richards_urea COMMAND $<TARGET_FILE:richards_checks> urea_full)
set_tests_properties(validation_richards_urea PROPERTIES LABELS "validation;richards" ENVIRONMENT
                     "${GRANFLOW_MPI_ENV}" TIMEOUT 900)

# Coupled mixture solver verification (issue 7): one CTest test per check; conservation also on
# 2 ranks. trends runs the reduced saturated dam break three times (validation).
add_executable(coupled_checks coupled_checks.cpp)
target_link_libraries(coupled_checks PRIVATE granflow granflow_warnings)
foreach(check rest dry_limit held_grains conservation conservation3d)
  add_test(NAME coupled_${check} COMMAND $<TARGET_FILE:coupled_checks> ${check})
  set_tests_properties(coupled_${check} PROPERTIES LABELS "coupled" ENVIRONMENT
                       "${GRANFLOW_MPI_ENV}" TIMEOUT 600)
endforeach()
add_test(NAME coupled_conservation_np2
         COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np 2 $<TARGET_FILE:coupled_checks>
                 conservation)
set_tests_properties(coupled_conservation_np2 PROPERTIES LABELS "mpi;coupled" ENVIRONMENT
                     "${GRANFLOW_MPI_ENV}" TIMEOUT 600)
add_test(NAME validation_coupled_trends COMMAND $<TARGET_FILE:coupled_checks> trends)
set_tests_properties(validation_coupled_trends PROPERTIES LABELS "validation;coupled" ENVIRONMENT
                     "${GRANFLOW_MPI_ENV}" TIMEOUT 1800)
# Bagnold μ(I) incline (issue 4 verification): the steady profile (t = 350) vs the exact solution,
# L2 at 32 cells <= Gerris's 3.4e-3, L2 order >= 1.8 from 16 cells up, drift over the last 10 time
# units <= 1e-5. 8-32 cells (about 20 s); with 64 cells (about 1 min more): label "long".
add_executable(bagnold_incline bagnold_incline.cpp)
target_link_libraries(bagnold_incline PRIVATE granflow granflow_warnings)
add_test(NAME validation_bagnold_incline
         COMMAND $<TARGET_FILE:bagnold_incline> ${CMAKE_SOURCE_DIR}/cases/bagnold_incline.yaml
                 --cells 8,16,32 --check 3.4e-3 1.8 1e-5)
set_tests_properties(validation_bagnold_incline PROPERTIES LABELS "validation" ENVIRONMENT
                     "${GRANFLOW_MPI_ENV}" TIMEOUT 600)
add_test(NAME validation_bagnold_incline_64
         COMMAND $<TARGET_FILE:bagnold_incline> ${CMAKE_SOURCE_DIR}/cases/bagnold_incline.yaml
                 --cells 8,16,32,64 --check 3.4e-3 1.8 1e-5)
set_tests_properties(validation_bagnold_incline_64 PROPERTIES LABELS "validation;long" ENVIRONMENT
                     "${GRANFLOW_MPI_ENV}" TIMEOUT 1200)

# The helper scripts and tools (issue 19): dissertation_figures.sh interrupted and resumed, the
# plot scripts' refusals and left-out panels, dambreak_compare's --n2 (seconds each, 15 s at most).
granflow_script_tests(scripts figures_interrupt_resume figures_rerun_choice plot_run_no_front
                      plot_saturated_dry dambreak_compare)

# Run folders, checkpoints, signals and errors through the program (issue 19: items 1-16).
# disk_full mounts a small tmpfs (root in a container that allows it; else skipped, code 77).
granflow_script_tests(reliability checkpoint_identity restart_folders folder_lock large_end_time
                      hangup_pipe stop_in_substeps mpirun_signals disk_full input_errors)

# Fuzz test of `granflow check` through the real program (issue 19): 2000 random mutants of the
# shipped cases, two at a time (about 3 minutes on 2 cores); each exits 0 or 2, within 20 s, and a
# refusal is one line "granflow: error: FILE:LINE: KEY: ..." with LINE > 0. The seed varies per
# run and is printed; GRANFLOW_FUZZ_SEED replays it (tests/integration/case_fuzz_cli.py).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME case_fuzz_cli
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/case_fuzz_cli.py
                   $<TARGET_FILE:granflow_cli> ${CMAKE_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/case_fuzz_cli)
  set_tests_properties(case_fuzz_cli PROPERTIES LABELS "fuzz;cli" ENVIRONMENT "${GRANFLOW_MPI_ENV}"
                       TIMEOUT 600)
endif()
