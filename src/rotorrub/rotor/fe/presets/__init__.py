"""Packaged finite-element rotor presets (commented TOML; `rotorrub show-preset NAME`)."""
