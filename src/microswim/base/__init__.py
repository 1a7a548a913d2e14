"""The base layer: what every package above it needs and nothing of the model.

It imports nothing of microswim outside itself, so that any package may use it without pulling in
another (the import-graph test, ``tests/test_import_graph.py``, checks the floors):

- :mod:`.model`: :class:`~.model.StrictModel`, the pydantic base of every input record (unknown keys
  refused, frozen, no inf or NaN);
- :mod:`.errors`: :func:`~.errors.error_text`, a pydantic error as a message for the user (the
  field, what is wrong, the keys allowed there);
- :mod:`.toml`: reading a TOML input file with named errors (:func:`~.toml.read_toml`) and writing
  one (:func:`~.toml.dumps_toml`);
- :mod:`.paths`: dotted paths into a scenario dict (``microswimmers.0.radius``);
- :mod:`.files`: files written whole or not at all (sweep, study and calibration folders);
- :mod:`.pool`: the process pool (or a Dask cluster) and its workers (:mod:`.workers`, ended with
  the parent however it ends);
- :mod:`.locking`: one writer per result file or folder;
- :mod:`.seeds`: independent seeds from one root seed;
- :mod:`.progress`: progress bars on a terminal, a line every few percent in a log.
"""
