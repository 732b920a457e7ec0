"""The output declarations of bridgetrain.components (one module per declaring module, same name)."""
