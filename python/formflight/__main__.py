"""`python -m formflight` runs the command line."""

from formflight.cli.main import app

app()
