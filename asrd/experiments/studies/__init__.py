"""Studies that train runs of their own beside a spec's.

- ``ablate``: "adaptive, or just tighter?": fixed-SRD controls at the ε each ASRD member ended with;
- ``tune``: choosing ASRD's q by successive halving, every candidate × seed a member of one process.
"""
