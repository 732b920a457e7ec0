"""The outputs and metrics that ``bridgetrain.fatigue`` writes (its declarations, importing no code)."""
from bridgetrain.declarations import declare

OWNER = "fatigue command"
declare(OWNER, "fatigue/moment_ranges", "N m", ("cycle",),
        "rainflow (ASTM E1049-85) ranges of the link's train-induced M_y (bridge/links/moment), one per cycle; "
        "group attrs link, x [m], modulus [m3] (NaN: none), gamma_Ff, gamma_Mf, max_moment_range [N m], "
        "static_moment_range [N m], dynamic_factor, cycles")
declare(OWNER, "fatigue/ranges", "Pa", ("cycle",),
        "rainflow stress ranges M_y / W of the link (with a section modulus W), one per cycle")
declare(OWNER, "fatigue/counts", "-", ("cycle",), "count of each rainflow cycle: 1 (full) or 0.5 (half)")
declare(OWNER, "fatigue/detail_category", "Pa", ("detail_category",),
        "EN 1993-1-9 detail categories Delta sigma_C (the axis of fatigue/damage)")
declare(OWNER, "fatigue/damage", "-", ("detail_category",),
        "Palmgren-Miner damage sum n_i / N_i of the run's cycles on the EN 1993-1-9 Fig. 7.1 curve of each "
        "detail category, with gamma_Ff and gamma_Mf (group attrs)")
