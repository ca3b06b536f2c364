"""A granflow simulation in this Python process.

    sim = granflow.Simulation(case, output="runs/x")   # run folder, initial state and outputs
    sim.run(until=0.1)        # steps to t = 0.1 s exactly (a step is shortened to land on it)
    gamma = sim.field("gamma")
    sim.set_field("gamma", gamma * 0.5)
    sim.run()                 # to time.end, then the final frame, checkpoint and manifest

It is the command line's simulation (granflow::Simulation): the same steps, outputs and run
folder rules, so a case run here equals `granflow run` of it bit for bit.
"""

import os

import _granflow

from .case import Case, CaseError

DivergenceError = _granflow.DivergenceError


def _case_errors(call, *args, **kwargs):
    """Calls into the extension, turning its case errors (ValueError with the parts) into
    CaseError."""
    try:
        return call(*args, **kwargs)
    except ValueError as error:
        if len(error.args) == 5 and isinstance(error.args[0], str):
            raise CaseError(*error.args) from None
        raise


class Simulation:
    """One run of a case. Creating it prepares the run folder (`output`; by default
    runs/<case name>, as the command line) and writes the initial outputs.

    Arrays from field() are copies indexed [i, j] in 2-D and [i, j, k] in 3-D (x, y, z), in the
    field's layout (field_layouts(): "cell", or "face_x"/"face_y"/"face_z" for the faces normal
    to that axis, one more point than cells along it on a wall-bounded axis). Under mpirun each
    rank holds its block; field(name, gather=True) gives the whole field on rank 0 (None on the
    others)."""

    def __init__(self, case, output=None, force=False, log=False, petsc_options=None):
        if not isinstance(case, Case):
            case = Case.load(case)
        self.case = case
        if petsc_options:
            _granflow.insert_petsc_options(
                petsc_options if isinstance(petsc_options, str) else " ".join(petsc_options))
        folder = os.fspath(output) if output is not None else ""
        self._sim = _case_errors(_granflow.Simulation, case.text, case.source, folder, force, log,
                                 case.overrides)

    # --- stepping ---------------------------------------------------------------------------
    def step(self):
        """One time step, with the outputs that fall due. Raises DivergenceError if a state
        field became NaN/Inf (the state is rolled back to the step before)."""
        self._sim.step()

    def run(self, until=None):
        """Steps to `until` (s), or to the end time. To the end, it finishes the run as the
        command line does: final frame, checkpoint and manifest; a stop signal (Ctrl-C) writes a
        checkpoint and raises KeyboardInterrupt, a divergence keeps the last good checkpoint and
        raises DivergenceError. Returns the simulated time."""
        status = self._sim.run(until)
        if status == "interrupted":
            raise KeyboardInterrupt(f"granflow run stopped at t = {self.time} s; "
                                    f"checkpoint in {self.folder}/checkpoints")
        if status == "diverged":
            raise DivergenceError(f"the run diverged at t = {self.time} s; the last good state is "
                                  f"in {self.folder}/checkpoints (see run.log)")
        return self.time

    def finish(self):
        """Final outputs (frame, checkpoint, manifest) where stepping by hand; once."""
        self._sim.finish()

    def __enter__(self):
        return self

    def __exit__(self, kind, value, traceback):
        if kind is None and not self._sim.closed:
            self.finish()
        return False

    # --- state --------------------------------------------------------------------------------
    @property
    def time(self):
        return self._sim.time

    @property
    def steps(self):
        return self._sim.steps

    @property
    def last_dt(self):
        return self._sim.last_dt

    @property
    def end_time(self):
        return self._sim.end_time

    @property
    def finished(self):
        """Whether the end time is reached."""
        return self._sim.finished

    @property
    def folder(self):
        return self._sim.folder

    @property
    def grid(self):
        """dict: dimension, cells, origin, spacing, extent, rank, ranks, and this rank's block of
        cells (owned_cells_lo, owned_cells_size)."""
        return self._sim.grid()

    def field_layouts(self):
        """{name: layout} of every field the solver holds."""
        return self._sim.field_layouts()

    def field(self, name, gather=False):
        """A copy of a field as a NumPy array (see the class docstring for the layout)."""
        self._check_field(name)
        result = self._sim.field(name, gather)
        if gather and self.grid["rank"] != 0:
            return None
        return result

    def set_field(self, name, values):
        """Writes a field from an array of this rank's block shape or of the whole field's; the
        next step sees it."""
        self._check_field(name)
        self._sim.set_field(name, values)

    def write_frame(self):
        """A VTK frame of the current state, now."""
        self._sim.write_frame()

    def write_checkpoint(self):
        """A checkpoint of the current state, now; returns its path."""
        return self._sim.write_checkpoint()

    @property
    def monitors(self):
        """The monitors so far (monitors.csv of the run folder) as a pandas DataFrame."""
        import pandas

        return pandas.read_csv(os.path.join(self.folder, "monitors.csv"))

    def _check_field(self, name):
        layouts = self._sim.field_layouts()
        if name not in layouts:
            raise KeyError(f"no field '{name}'; the solver has: {', '.join(sorted(layouts))}")

    def __repr__(self):
        return f"<granflow.Simulation {self.case.source} t={self.time} step={self.steps}>"
