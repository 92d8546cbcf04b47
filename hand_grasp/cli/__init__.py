"""Command-line tools (one file per executable)."""
