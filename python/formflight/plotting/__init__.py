"""Figures of formflight results (matplotlib, PNG)."""
