"""The problem language: grammar, syntax tree and the builder of the model."""
