"""apprentice: a robot apprentice learns to clean a table by reinforcement learning, sped up by
a teacher's spoken advice (Cruz et al., IJCNN 2015), modelled as Drake system diagrams.

The package has three parts: ``apprentice.systems`` (one Drake LeafSystem per module, each beside
the plain-Python core it wraps), ``apprentice.diagrams`` (builders that wire the systems into
Diagrams, and their configs) and ``apprentice`` itself (the application layer: CLI, experiment
runner, results and plots).
"""

__version__ = "0.1.0"
