// granflow command-line front end: a thin layer over the library (src/granflow/).
//
//   granflow run CASE.yaml [--set KEY=VALUE ...] [--output DIR] [--force] [--restart CHECKPOINT]
//                [--accept-changed-settings] [--progress-interval S] [PETSc options]
//   granflow check CASE.yaml [--set KEY=VALUE ...]
//   granflow --help | --version
//
// Exit codes: 0 success, 1 run-time failure, 2 bad input (case file or command line),
// 3 the run diverged, 128 + signal when stopped by SIGINT/SIGTERM/SIGHUP/SIGPIPE/SIGUSR2.

#include <petscsys.h>
#include <petscversion.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "granflow/case/case_overrides.hpp"
#include "granflow/case/case_parser.hpp"
#include "granflow/sim/case_check.hpp"
#include "granflow/sim/simulation.hpp"
#include "granflow/util/input_error.hpp"
#include "granflow/util/petsc_error.hpp"
#include "granflow/util/stop_signals.hpp"
#include "granflow/version.hpp"

namespace {

constexpr int kExitFailure = 1, kExitBadInput = 2, kExitDiverged = 3;

const char* kUsage = R"(granflow - granular dam-break flow simulator

usage:
  granflow run CASE.yaml [--set KEY=VALUE ...] [--output DIR] [--force] [--restart CHECKPOINT]
               [PETSc options]
  granflow check CASE.yaml [--set KEY=VALUE ...]
  granflow --help
  granflow --version

commands:
  run      run a case; results go to runs/<case name>/ (or --output DIR)
  check    validate a case file without running it (nothing is written)

options:
  --set KEY=VALUE        change one key of the case, e.g. --set materials.grains.mu_s=0.4
                         --set time.end=2 (repeatable, applied in order; a missing key is
                         added). Checked like the file; the run's case.yaml holds the edited
                         case and its manifest.yaml lists the overrides
  --output DIR           run folder (default runs/<case name>)
  --force                empty an existing run folder first (only a granflow run folder)
  --restart CHECKPOINT   continue from a checkpoint (.h5 in a run's checkpoints/ folder), in
                         that run's folder (the default) or in a new one (--output)
  --accept-changed-settings
                         with --restart: continue although the case's physics settings differ
                         from the checkpoint's (time, output and solver_options may always
                         change; every change is recorded in the manifest)
  --progress-interval S  without a terminal, a progress line in run.log every S s (default 10)
  -<petsc_option> value  any PETSc option, e.g. -log_view, -ns_ksp_monitor

parallel: mpirun -np N granflow run CASE.yaml
case file format: docs/case-format.md
)";

struct Arguments {
  std::string command;
  std::string case_file;
  std::vector<granflow::CaseOverride> overrides;
  granflow::RunOptions options;
  std::vector<char*> petsc_argv;  // what PETSc sees: argv[0] and the PETSc options
};

// Splits our own arguments from PETSc's. Throws std::invalid_argument on a bad command line.
Arguments parseArguments(int argc, char** argv) {
  Arguments args;
  args.petsc_argv.push_back(argv[0]);
  std::string command_line = argv[0];
  for (int i = 1; i < argc; ++i) command_line += std::string(" ") + argv[i];
  args.options.command_line = command_line;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const std::string& flag) -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h" || a == "--version") {
      args.command = a == "--version" ? "version" : "help";
      return args;
    } else if (a == "--set") {
      args.overrides.push_back(granflow::parseOverride(value(a)));
      args.options.overrides.push_back(args.overrides.back().text());
    } else if (a == "--output") {
      args.options.output_folder = value(a);
    } else if (a == "--force") {
      args.options.force = true;
    } else if (a == "--restart") {
      args.options.restart_from = value(a);
    } else if (a == "--accept-changed-settings") {
      args.options.accept_changed_settings = true;
    } else if (a == "--progress-interval") {
      const std::string text = value(a);
      char* end = nullptr;
      const double seconds = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0' || !(seconds > 0) || seconds > 1e6)
        throw std::invalid_argument("--progress-interval " + text +
                                    ": not a number of seconds in (0, 1e6]");
      args.options.progress_log_interval = seconds;
    } else if (a.rfind("--", 0) == 0) {
      throw std::invalid_argument("unknown option " + a + " (see granflow --help)");
    } else if (a.size() > 1 && a[0] == '-') {
      args.petsc_argv.push_back(argv[i]);  // a PETSc option and, maybe, its value
      if (i + 1 < argc && argv[i + 1][0] != '-') args.petsc_argv.push_back(argv[++i]);
    } else if (args.command.empty()) {
      args.command = a;
    } else if (args.case_file.empty()) {
      args.case_file = a;
    } else {
      throw std::invalid_argument("unexpected argument '" + a + "'");
    }
  }
  if (args.command.empty()) throw std::invalid_argument("no command given (see granflow --help)");
  if (args.command != "run" && args.command != "check")
    throw std::invalid_argument("unknown command '" + args.command + "' (allowed: run, check)");
  if (args.case_file.empty()) throw std::invalid_argument(args.command + " needs a case file");
  if (args.options.accept_changed_settings && !args.options.restart_from)
    throw std::invalid_argument("--accept-changed-settings goes with --restart");
  if (args.command == "check" &&
      (args.options.restart_from || args.options.force || !args.options.output_folder.empty()))
    throw std::invalid_argument("check takes only a case file");
  args.options.case_file = args.case_file;
  return args;
}

void printVersion() {
  std::printf("granflow %s (git %s), PETSc %d.%d.%d\n", granflow::kVersion, granflow::kGitCommit,
              PETSC_VERSION_MAJOR, PETSC_VERSION_MINOR, PETSC_VERSION_SUBMINOR);
}

int rankZero() {
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  return rank == 0;
}

int runCommand(const Arguments& args) {
  granflow::RunOptions options = args.options;
  granflow::CaseConfig config;
  if (args.overrides.empty()) {
    config = granflow::loadCase(args.case_file);
  } else {
    const std::string text = granflow::applyOverrides(granflow::readCaseText(args.case_file),
                                                      args.overrides, args.case_file);
    config = granflow::parseCase(text, args.case_file);
    options.case_text = text;
  }
  if (args.command == "check") {
    // Everything but the grid: check allocates nothing, so a case too large is refused at once.
    const granflow::CaseEstimate estimate = granflow::checkCase(PETSC_COMM_WORLD, config);
    std::string memory = "memory needed about " + granflow::formatBytes(estimate.bytes);
    if (estimate.available_bytes > 0)
      memory += " (" + granflow::formatBytes(estimate.available_bytes) + " available here)";
    if (rankZero())
      std::printf("%s: valid case '%s' (%s solver, %d-D, %lld cells); %s\n", args.case_file.c_str(),
                  config.name.c_str(), toString(config.solver.type).c_str(), config.grid.dimension,
                  estimate.cells, memory.c_str());
    return 0;
  }
  granflow::Simulation simulation(PETSC_COMM_WORLD, config, options);
  switch (simulation.run()) {
    case granflow::RunStatus::Completed:
      return 0;
    case granflow::RunStatus::Diverged:
      return kExitDiverged;
    case granflow::RunStatus::Interrupted:
      return 128 + granflow::agreedStopSignal();
  }
  return kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  try {
    args = parseArguments(argc, argv);
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "granflow: %s\n", error.what());
    return kExitBadInput;
  }
  if (args.command == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (args.command == "version") {
    printVersion();
    return 0;
  }

  int petsc_argc = static_cast<int>(args.petsc_argv.size());
  args.petsc_argv.push_back(nullptr);
  char** petsc_argv = args.petsc_argv.data();
  if (PetscInitialize(&petsc_argc, &petsc_argv, nullptr, nullptr) != 0) return kExitFailure;
  granflow::usePetscExceptions();
  int code = 0;
  try {
    code = runCommand(args);
  } catch (const granflow::CaseError& error) {
    if (rankZero()) std::fprintf(stderr, "granflow: error: %s\n", error.what());
    code = kExitBadInput;
  } catch (const granflow::InputError& error) {
    if (rankZero()) std::fprintf(stderr, "granflow: error: %s\n", error.what());
    code = kExitBadInput;
  } catch (const std::exception& error) {
    if (rankZero()) std::fprintf(stderr, "granflow: error: %s\n", error.what());
    code = kExitFailure;
  }
  PetscFinalize();
  return code;
}
