"""Drake LeafSystems of PPAL, one per file."""
