"""Plain functions that wire models and systems into Drake Diagrams."""
