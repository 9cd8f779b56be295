"""Opponent models and their recognition (study S3)."""
