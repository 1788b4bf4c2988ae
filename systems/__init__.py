"""The apprentice's systems, one subpackage per module of the paper's Fig. 1.

Each subpackage holds plain-Python cores (importable and testable without Drake) and the thin
Drake LeafSystems that wrap them. Imports run one way: the base modules here (``errors``,
``atomic_file``, ``yaml_file``) -> ``task`` -> ``learning``, ``affordance``, ``speech``,
``baxter`` -> ``apprentice.diagrams`` -> the application (``apprentice``).
"""
