"""Terrains: exact height functions plus the Drake geometry that matches them."""

from models.terrain.base import FlatTerrain, Terrain
from models.terrain.factory import (
    TERRAIN_KINDS,
    FlatConfig,
    make_terrain,
    sample_terrain_config,
    sample_terrain_kind,
    terrain_config_from_vector,
    terrain_from_config,
    terrain_parameter_bounds,
    terrain_parameter_vector,
)
from models.terrain.hilly import HillyConfig, HillyTerrain
from models.terrain.slope import SlopeConfig, SlopeTerrain
from models.terrain.stairs import StairsConfig, StairsTerrain
from models.terrain.world import TerrainWorld

__all__ = [
    "TERRAIN_KINDS", "FlatConfig", "FlatTerrain", "HillyConfig", "HillyTerrain", "SlopeConfig", "SlopeTerrain",
    "StairsConfig", "StairsTerrain", "Terrain", "TerrainWorld", "make_terrain", "sample_terrain_config",
    "sample_terrain_kind", "terrain_config_from_vector", "terrain_from_config", "terrain_parameter_bounds",
    "terrain_parameter_vector",
]
