"""The ``navlab`` command line (a thin layer over the library)."""
