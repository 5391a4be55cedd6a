"""A case module that calls sys.exit while being imported (tests/hostile/state_corpus.py)."""
import sys

sys.exit(3)
