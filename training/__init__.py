"""PPO training over many simulation Diagrams."""
