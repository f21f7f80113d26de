"""Tools a mechanician uses around a run: ``info``, ``xdmf``, ``repair``, ``schema``, ``new``.

Each command lives in its own module; ``simcontact/cli_tools.py`` registers them on the
command line.
"""
