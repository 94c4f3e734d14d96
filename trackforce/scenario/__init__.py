"""Scenario files (SCENARIO.md): loading and validating TOML, running them, writing outputs."""
