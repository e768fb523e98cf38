"""Terrains: exact height functions plus the Drake geometry that matches them."""

from models.terrain.base import FlatTerrain, Terrain

__all__ = ["FlatTerrain", "Terrain"]
