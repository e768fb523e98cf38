"""What the world is made of: morphologies, terrains, actuator models."""
