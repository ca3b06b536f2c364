"""granflow from Python: cases, in-process simulations, run folders and sweeps.

    import granflow
    case = granflow.Case.load("cases/water_dam_break.yaml")
    case["time.end"] = 0.2                      # validated at once: granflow.CaseError
    sim = granflow.Simulation(case, output="runs/wdb")
    sim.run(until=0.1)
    gamma = sim.field("gamma")                  # NumPy array, cell layout
    run = granflow.read_run("runs/wdb")         # manifest, monitors, profiles, fields
    table = granflow.sweep(case, {"materials.water.viscosity": [1e-3, 2e-3]}, jobs=2)

The compiled part is the extension module `_granflow` (python/bindings.cpp), built with the
C++ library; scripts/install-python.sh makes both importable (setup.sh runs it).
"""

from .case import Case, CaseError
from .results import Run, read_run
from .simulation import Simulation
from .sweep import sweep

__all__ = ["Case", "CaseError", "Run", "Simulation", "read_run", "sweep"]
