"""Files and stores: the one writer and the one Zarr store class, below every layer that writes.

``outputs``: atomic files, the mark rotorrub puts on everything it writes
(so it never overwrites a file it did not write), owned folders and locks,
figures (``save_figure``). ``stores``: ``Store``, the resumable Zarr store
of sweeps, basin scans and branches (atomic creation, ``--resume`` with its
settings compared, ``--overwrite`` of its own stores only, a lock, every
chunk verified). A new kind of output file goes here, as a writer that
marks and writes atomically; the layers above call it and never open a file
for writing themselves (``tests/test_architecture.py`` checks it).
"""
