"""Drake LeafSystems of the cleaning apprentice, each beside the plain-Python core it wraps."""
