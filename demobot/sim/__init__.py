"""Batched simulator backends behind one torch interface (registry ``sim``)."""
