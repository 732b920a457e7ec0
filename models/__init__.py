"""Physical parts of the model: span, supports, damping, trains of axles, motion, presets (data)."""
