"""Temporal segmentation of the full-body trajectory at keyframes (report algorithm 1)."""
