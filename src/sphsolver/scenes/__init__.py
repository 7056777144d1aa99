"""Scenes: one module per scene, each a function returning a Scene."""
