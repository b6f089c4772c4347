"""The command line: Typer commands (``app``), their shared options (``options``) and the console
with its progress bars (``console``). A command parses options, resolves one config, calls one
function and turns known errors into one line and an exit code. May import anything below it;
nothing imports it.
"""
