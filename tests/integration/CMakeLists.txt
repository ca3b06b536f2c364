# Integration tests: MPI grid checks and end-to-end runs of the granflow program.
# OpenMPI refuses to run as root (CI and these machines run as root) unless told it may.
set(GRANFLOW_MPI_ENV
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  OMPI_MCA_btl_vader_single_copy_mechanism=none)

# The test programs of support/check_harness.hpp: each is a list of named checks, and
# `PROGRAM CHECK` runs one. granflow_check_program(PROGRAM) builds one;
# granflow_checks(PROGRAM [PREFIX P] [RANKS N...] [LABELS L...] [TIMEOUT S] [ARGS A...] CHECKS C...)
# registers a CTest test per check, named P_C (P: the program's name unless given), run directly
# when RANKS is empty, else P_C_npN under mpirun for each N, so a failing check is a failed test
# of its own name. A test PROGRAM_registered (granflow_checks_registered) fails unless the checks
# registered are exactly the program's.
function(granflow_check_program program)
  add_executable(${program} ${program}.cpp)
  target_link_libraries(${program} PRIVATE granflow granflow_warnings)
  target_include_directories(${program} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${program} PRIVATE GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             GRANFLOW_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")
endfunction()

function(granflow_checks program)
  cmake_parse_arguments(ARG "" "PREFIX;TIMEOUT" "RANKS;LABELS;ARGS;CHECKS" ${ARGN})
  if(NOT ARG_PREFIX)
    set(ARG_PREFIX ${program})
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  foreach(check ${ARG_CHECKS})
    set_property(GLOBAL APPEND PROPERTY granflow_checks_of_${program} ${check})
    if(ARG_RANKS)
      foreach(ranks ${ARG_RANKS})
        list(APPEND names ${ARG_PREFIX}_${check}_np${ranks})
        add_test(NAME ${ARG_PREFIX}_${check}_np${ranks}
                 COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${ranks}
                         $<TARGET_FILE:${program}> ${check} ${ARG_ARGS})
      endforeach()
    else()
      list(APPEND names ${ARG_PREFIX}_${check})
      add_test(NAME ${ARG_PREFIX}_${check} COMMAND $<TARGET_FILE:${program}> ${check} ${ARG_ARGS})
    endif()
  endforeach()
  set_tests_properties(${names} PROPERTIES LABELS "${ARG_LABELS}" ENVIRONMENT
                       "${GRANFLOW_MPI_ENV}" TIMEOUT ${ARG_TIMEOUT})
endfunction()

function(granflow_checks_registered program)
  get_property(checks GLOBAL PROPERTY granflow_checks_of_${program})
  list(REMOVE_DUPLICATES checks)
  string(REPLACE ";" "," checks "${checks}")
  add_test(NAME ${program}_registered COMMAND $<TARGET_FILE:${program}> --expect-checks ${checks})
  set_tests_properties(${program}_registered PROPERTIES LABELS "registered" ENVIRONMENT
                       "${GRANFLOW_MPI_ENV}" TIMEOUT 60)
endfunction()

granflow_check_program(grid_ghosts)
granflow_checks(grid_ghosts RANKS 1 2 4 LABELS mpi TIMEOUT 120 CHECKS 2d 3d)
granflow_checks_registered(grid_ghosts)

# The structured multigrid preconditioners on 1-4 ranks: pressure and implicit viscous solves.
granflow_check_program(pressure_ranks)
granflow_checks(pressure_ranks RANKS 1 2 3 4 LABELS mpi TIMEOUT 120
                CHECKS open2d open2d_deep closed_periodic2d open3d odd_periodic2d)
granflow_checks_registered(pressure_ranks)
granflow_check_program(viscous_ranks)
granflow_checks(viscous_ranks RANKS 1 2 3 4 LABELS mpi TIMEOUT 120
                CHECKS open2d periodic2d open3d odd_periodic2d rough2d)
granflow_checks_registered(viscous_ranks)

# A write that fails on one rank makes every rank throw (issue 19): 2 and 3 ranks.
granflow_check_program(collective_write)
granflow_checks(collective_write RANKS 2 3 LABELS mpi TIMEOUT 60
                CHECKS nobody_fails one_fails several_fail monitors_unwritable)
granflow_checks_registered(collective_write)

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

granflow_check_program(two_phase_checks)
granflow_checks(two_phase_checks PREFIX two_phase RANKS 1 2 LABELS mpi two_phase
                CHECKS hydrostatic_2d hydrostatic_3d closed_box viscous_heavy_phase
                       still_air_open_side dam_break_3d face_density_2d face_density_3d
                       granular_column granular_under_tall_air gate_holds_water granular_gate
                       granular_channel_3d coulomb_slip sheet_on_slope gravity_wave_step)
granflow_checks_registered(two_phase_checks)

# Validation against experiments (tens of seconds in Release): label "validation", which the
# sanitizer pass of scripts/test.sh leaves out.
# validation_SCENARIO: cli_test.sh SCENARIO with the labels and time limit given.
function(granflow_validation_script scenario labels timeout)
  add_test(NAME validation_${scenario}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${scenario} ${CMAKE_BINARY_DIR}
                   ${CMAKE_SOURCE_DIR})
  set_tests_properties(validation_${scenario} PROPERTIES LABELS "${labels}" ENVIRONMENT
                       "${GRANFLOW_MPI_ENV}" TIMEOUT ${timeout})
endfunction()
granflow_validation_script(dam_break validation 900)
granflow_validation_script(granular_column validation 900)
granflow_validation_script(granular_sensitivity validation 1200)
# Three full-reservoir Rebillout runs (minutes): label "long" (CI sets GRANFLOW_LONG_TESTS=1).
granflow_validation_script(rebillout_slopes "validation;long" 1800)
# Five Mangeney runs (minutes): the mu(I) parameter trends of sec. 4.10.1, label "long".
granflow_validation_script(mangeney_sensitivity "validation;long" 1800)

# Porous-medium verification (issue 5): Darcy column, still block, volume (seconds).
granflow_check_program(porous_checks)
granflow_checks(porous_checks PREFIX porous RANKS 1 2 LABELS mpi porous
                CHECKS darcy_low_speed darcy_high_speed still_block dam_break_volume
                       open_volume_balance)
granflow_checks_registered(porous_checks)

# Porous-medium validation (issue 5): steady urea drainage vs Dupuit-Charny, Lin (1998) dam break,
# the seepage-face domain of the transient urea case vs the full channel (about 90 s).
granflow_check_program(porous_validation)
granflow_checks(porous_validation PREFIX validation_porous LABELS validation TIMEOUT 1200
                ARGS ${CMAKE_SOURCE_DIR} CHECKS dupuit lin truncation)
granflow_checks_registered(porous_validation)

# Richards solver verification (issue 6): one CTest test per check, seconds each.
granflow_check_program(richards_checks)
granflow_checks(richards_checks PREFIX richards LABELS richards
                CHECKS celia2 celia1 picard_newton seepage urea restart switching column3d
                       flux_fixed steep_dry urea_picard balance_terms patches
                       series ponding anisotropy sources thiem recharge exit_height
                       anisotropy_rotated)
granflow_checks(richards_checks PREFIX richards RANKS 2 LABELS mpi richards
                CHECKS ranks patches balance_terms sources anisotropy_rotated thiem)
# The steady urea case to 2 h (about 5-10 s serial); the urea transient as shipped (1 cm cells,
# 40 min; about 10-20 s serial).
granflow_checks(richards_checks PREFIX validation_richards LABELS validation richards TIMEOUT 900
                CHECKS urea_steady urea_full)
granflow_checks_registered(richards_checks)

# Coupled mixture solver verification (issue 7): one CTest test per check; conservation and the
# dilatancy checks (issue 23) also on 2 ranks. trends runs the reduced saturated dam break three
# times (validation).
granflow_check_program(coupled_checks)
granflow_checks(coupled_checks PREFIX coupled LABELS coupled TIMEOUT 600
                CHECKS rest dry_limit held_grains conservation conservation3d dilatancy_off
                       dilatancy_signs dilatancy_friction)
granflow_checks(coupled_checks PREFIX coupled RANKS 2 LABELS mpi coupled TIMEOUT 600
                CHECKS conservation dilatancy_off dilatancy_signs dilatancy_friction)
granflow_checks(coupled_checks PREFIX validation_coupled LABELS validation coupled TIMEOUT 1800
                CHECKS trends)
granflow_checks_registered(coupled_checks)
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
                      plot_saturated_dry plot_groundwater dambreak_compare)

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
