"""The `lvla` command groups, one module each, registered by :mod:`lvla.cli`."""
