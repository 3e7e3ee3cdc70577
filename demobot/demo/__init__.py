"""Demonstrations on disk: the format, its validating reader and writer, importers and the synthetic generator."""
