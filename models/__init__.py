"""The project's data: robot and scene models, sentences, weights, microphones, paper figures."""

from pathlib import Path

MODELS_DIR = Path(__file__).resolve().parent
"""The installed ``models`` folder (``apprentice.models``): where every shipped file lives."""
