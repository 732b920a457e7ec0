"""The outputs that ``bridgetrain.solver_settings`` writes (its declarations, importing no code),
and the two intervals they name."""
from bridgetrain.declarations import declare

FREIGHT_OUTPUT_STEP = 2.0e-3     # s, default sampling of freight-train runs: every k-th step, k h <= 2 ms (>= 500 Hz)
LAGGED_UPDATE_INTERVAL = 2.0e-3  # s, least time between two rewrites of the profile law's lagged terms

for _name, _unit, _meaning in (
        ("time_step", "s", "integration time step h (solver.time_step, or its default rule)"),
        ("output_step", "s", "output sampling interval (solver.output_step, or automatic: for freight trains k h "
                             f"within {1e3 * FREIGHT_OUTPUT_STEP:g} ms, else every step), taken to the nearest whole "
                             "number of steps"),
        ("lagged_update_interval", "s", "least time between two rewrites of the profile law's lagged terms "
                                        f"({1e3 * LAGGED_UPDATE_INTERVAL:g} ms)"),
        ("spectral_radius", "-", "generalized-alpha spectral radius at infinite frequency"),
        ("discontinuous_iterations", "-", "most solutions of a step in the discontinuous iteration (contacts, stops, "
                                          "friction changing state)"),
        ("discontinuous_tolerance", "N", "post-Newton force error below which a step's discontinuous iteration ends"),
        ("end_time", "s", "simulated time (solver.end_time, or until the last axle has left plus solver.after_time)"),
        ("gravity", "m s-2", "gravitational acceleration of the dead load")):
    declare("SolverSettings", f"solver/{_name}", _unit, (), _meaning)
