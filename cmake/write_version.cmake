# Writes generated/granflow/version.hpp with the current git commit. Run at every build (not only
# at configure time), so `granflow --version` and the run manifests never name a stale commit;
# configure_file leaves the file untouched when nothing changed, so nothing recompiles needlessly.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE GRANFLOW_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT git_result EQUAL 0 OR GRANFLOW_GIT_COMMIT STREQUAL "")
  set(GRANFLOW_GIT_COMMIT "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT dirty STREQUAL "")
    set(GRANFLOW_GIT_COMMIT "${GRANFLOW_GIT_COMMIT}-modified")
  endif()
endif()
configure_file(${SOURCE_DIR}/src/granflow/version.hpp.in ${BINARY_DIR}/generated/granflow/version.hpp @ONLY)
