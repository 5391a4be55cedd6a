"""A case module that raises while being imported (tests/hostile/state_corpus.py)."""
raise RuntimeError("boom")
