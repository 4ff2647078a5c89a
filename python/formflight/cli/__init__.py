"""The `formflight` command line."""
