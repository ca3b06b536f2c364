# Integration tests (CLI, MPI, restart): added below.
