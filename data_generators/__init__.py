"""Seeded synthetic data for every experiment; filled by the chapter issues."""
