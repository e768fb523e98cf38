"""LCM hardware interface: the controller Diagram on a real robot."""
