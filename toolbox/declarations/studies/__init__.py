"""The output declarations of bridgetrain.studies (one module per declaring module, same name)."""
