"""Where the `granflow` command-line program is: sweeps and tests run it as a subprocess."""

import os
import shutil


def granflow_executable() -> str:
    """The path of the `granflow` program, found in this order:

    1. the environment variable GRANFLOW_EXECUTABLE (CTest sets it to the build's binary);
    2. `_granflow.cli_executable`, the binary the compiled extension was built with;
    3. `granflow` on PATH.

    Raises FileNotFoundError saying what was tried when none gives a file.
    """
    tried = []
    from_env = os.environ.get("GRANFLOW_EXECUTABLE")
    if from_env:
        if os.path.isfile(from_env) and os.access(from_env, os.X_OK):
            return os.path.abspath(from_env)
        # A variable that is set but wrong is a mistake to report, not to silently skip.
        raise FileNotFoundError(
            f"GRANFLOW_EXECUTABLE={from_env}: no such executable file")
    tried.append("GRANFLOW_EXECUTABLE (not set)")
    try:
        import _granflow  # the compiled extension; absent until it is built and installed
    except ImportError:
        tried.append("_granflow.cli_executable (the extension module does not import)")
    else:
        built_with = getattr(_granflow, "cli_executable", None)
        if built_with and os.path.isfile(built_with):
            return built_with
        tried.append(f"_granflow.cli_executable ({built_with!r}: no such file)")
    on_path = shutil.which("granflow")
    if on_path:
        return on_path
    tried.append("granflow on PATH (not found)")
    raise FileNotFoundError("granflow executable not found; tried: " + "; ".join(tried) +
                            ". Set GRANFLOW_EXECUTABLE to the built binary (e.g. build/granflow).")
