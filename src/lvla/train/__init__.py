"""Training loops: STL encoder pre-training on robust semantics."""
