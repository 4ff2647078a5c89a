"""Self-contained HTML reports of formflight results."""
