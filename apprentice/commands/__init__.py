"""One module per ``apprentice`` subcommand (see ``apprentice.cli``)."""
