"""Sphinx configuration of the mpades API reference (``make docs``)."""

project = "mpades"
author = "the mpades authors"
extensions = ["sphinx.ext.autodoc"]
autodoc_default_options = {"members": True, "show-inheritance": True}
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_mock_imports: list[str] = []
html_theme = "alabaster"
exclude_patterns: list[str] = []
nitpicky = False
