"""Shared switch of the examples: BRIDGETRAIN_EXAMPLES_QUICK=1 (CI) cuts speeds, wagons and run
lengths so every example runs in seconds and never rots; unset, they run the real thing."""
import os

QUICK = os.environ.get("BRIDGETRAIN_EXAMPLES_QUICK") == "1"
