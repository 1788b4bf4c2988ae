"""Builders that wire the apprentice's systems into Drake Diagrams, and their configs."""
